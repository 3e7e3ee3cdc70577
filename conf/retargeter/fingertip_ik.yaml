# Report eq. 2: MANO joints -> Allegro joints + floating base, pinocchio Levenberg-Marquardt per frame.
name: fingertip_ik
iters: 100          # LM iterations per frame (warm-started from the previous frame)
damping: 1.0e-4
smooth: 1.0e-3      # pull towards the previous frame's solution
scale: null         # human -> robot size; null = ratio of the wrist-to-middle-fingertip chains
contact:            # the person's fingertip contacts stay on the objects (demobot/retarget/contact_anchors.py); null = off
  near: 0.015       # m: a human fingertip keypoint this close to an object's surface is anchored to it fully
                    # (the synthetic person's holding thumb keypoint sits 9-13 mm off: the pad is in between) ...
  far: 0.035        # ... and not at all beyond this
  offset: 0.010     # m off the surface: Allegro's 13.4 mm fingertip sphere minus a 3.4 mm squeeze
