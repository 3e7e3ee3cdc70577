# Report eq. 2: MANO joints -> Allegro joints + floating base, pinocchio Levenberg-Marquardt per frame.
name: fingertip_ik
iters: 100          # LM iterations per frame (warm-started from the previous frame)
damping: 1.0e-4
smooth: 1.0e-3      # pull towards the previous frame's solution
scale: null         # human -> robot size; null = ratio of the wrist-to-middle-fingertip chains
