"""Build the bimanual (or single-arm) scene with mujoco.MjSpec from composed example-robot-data URDFs.

Layout (DESIGN.md): world z-up, origin on the floor under the table centre. Each robot is the URDF
chain of demobot.robots.urdf attached at its base pose under the prefix "<name>/"; its links collide
through fitted primitives (demobot.scene.colliders), it is driven by one torque motor per joint (the
PD law and motor model live in the actuator plug-in), and gravity is compensated as the real arms do.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import trimesh

from demobot.errors import ConfigError
from demobot.objects import make_object
from demobot.robots.urdf import ARMS, HANDS, ChainNames, compose_chain, home_posture
from demobot.scene import colliders
from demobot.scene.info import ObjectInfo, RobotInfo, SceneInfo
from demobot.scene.scene import Scene
from demobot.scene.spec import SceneConfig

# Collision groups as contype bits: a pair collides when one's contype meets the other's conaffinity.
TABLE, OBJECT = 1, 2
_ROBOT_BITS = (4, 8)
SURFACE_SAMPLES = 512  # per object, for r_grasp's fingertip-to-surface distance (a 3x3-cm handle gets ~20)
_GEOM_TYPE = {"box": mujoco.mjtGeom.mjGEOM_BOX, "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
              "sphere": mujoco.mjtGeom.mjGEOM_SPHERE, "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER}


def _geom_size(prim: colliders.Primitive) -> list[float]:
    return [float(x) for x in prim.size] + [0.0] * (3 - len(prim.size))


def _mjcf_compiler(urdf: str) -> str:
    """URDF text with MuJoCo's compiler extension: keep fixed links as bodies, absolute mesh paths."""
    root = ET.fromstring(urdf)
    ext = ET.SubElement(root, "mujoco")
    ET.SubElement(ext, "compiler", strippath="false", fusestatic="false", balanceinertia="true",
                  discardvisual="false", angle="radian")
    return ET.tostring(root, encoding="unicode")


def _robot_spec(urdf: str, names: ChainNames, arm: str, hand: str, bit: int, cfg: SceneConfig) -> mujoco.MjSpec:
    rs = mujoco.MjSpec.from_string(_mjcf_compiler(urdf))
    meshes = {m.name: m for m in rs.meshes}
    others = sum(_ROBOT_BITS) & ~bit  # the other arm-hand: the two robots may touch each other
    affinity = TABLE | OBJECT | others | (bit if cfg.self_collision else 0)
    a, h = ARMS[arm], HANDS[hand]
    hand_joints = set(names.hand_joints)
    for j in rs.joints:
        p = h if j.name in hand_joints else a
        j.armature, j.frictionloss = p.armature, 0.0
        j.damping = [p.damping, 0.0, 0.0]  # MuJoCo 4: linear coefficient first
    for body in rs.bodies:
        if body.name == "world":
            continue
        body.gravcomp = 1.0
        geoms = list(body.geoms)
        vis = [g for g in geoms if g.contype == 0 and g.conaffinity == 0]
        col = [g for g in geoms if not (g.contype == 0 and g.conaffinity == 0)]
        src = [g for g in vis if g.type == mujoco.mjtGeom.mjGEOM_MESH] or [
            g for g in col if g.type == mujoco.mjtGeom.mjGEOM_MESH]
        for g in col:
            rs.delete(g)
        if not cfg.visual:
            for g in vis:
                rs.delete(g)
        if not src:
            continue
        pts = np.concatenate([
            colliders.link_vertices(meshes[g.meshname].file, meshes[g.meshname].scale, g.pos, g.quat) for g in src])
        prim = colliders.fit_box(pts) if body.name == names.palm else colliders.fit_capsule(pts)
        body.add_geom(name=f"{body.name}_collision", type=_GEOM_TYPE[prim.kind], pos=prim.pos, quat=prim.quat,
                      size=_geom_size(prim),
                      contype=bit, conaffinity=affinity, condim=3, friction=[1.0, 0.005, 0.0001],
                      # without the meshes the colliders are the robot a default render (the eval video) shows
                      group=3 if cfg.visual else 0, rgba=[0.9, 0.5, 0.2, 0.4 if cfg.visual else 1.0])
    if not cfg.visual:
        for m in list(rs.meshes):
            rs.delete(m)
    if cfg.self_collision:
        _exclude_neighbours(rs)
    return rs


def _add_object_geoms(spec: mujoco.MjSpec, body, asset, visual: bool) -> None:
    """The object's primitive colliders, its exact shape as a visual-only mesh, and that shape's inertia.

    The inertia is set on the body from the exact shape (round hole) rather than left to MuJoCo's
    per-geom sum, so that it does not change with the collider approximation (square opening).
    """
    group = 3 if visual else 0  # without the mesh, the colliders are what a default render shows
    for k, prim in enumerate(asset.colliders):
        body.add_geom(name=f"{asset.name}/collider{k}", type=_GEOM_TYPE[prim.kind], pos=prim.pos, quat=prim.quat,
                      size=_geom_size(prim), contype=OBJECT, conaffinity=TABLE | OBJECT | sum(_ROBOT_BITS),
                      condim=4, friction=[1.0, 0.01, 0.001], group=group, rgba=[0.2, 0.5, 0.9, 1])
    shape = asset.visual
    if visual:
        mesh = spec.add_mesh(name=f"{asset.name}/visual")
        mesh.uservert = np.asarray(shape.vertices, dtype=np.float32).ravel().tolist()
        mesh.userface = np.asarray(shape.faces, dtype=np.int32).ravel().tolist()
        body.add_geom(name=f"{asset.name}/visual", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh.name,
                      contype=0, conaffinity=0, group=2, density=0.0, rgba=[0.2, 0.5, 0.9, 1])
    # The pieces are closed and disjoint, so their concatenation's volume integrals are the shape's.
    shape.density = asset.density
    inertia = shape.moment_inertia  # about the centre of mass, object axes
    body.explicitinertial = True
    body.mass, body.ipos = float(shape.mass), shape.center_mass.tolist()
    body.fullinertia = [inertia[i, j] for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]


def _exclude_neighbours(rs: mujoco.MjSpec) -> None:
    """Exclude contacts between bodies up to two links apart (MuJoCo itself only filters parent-child)."""
    parent = {b.name: b.parent.name for b in rs.bodies if b.name != "world"}
    for b in parent:
        p = parent.get(b)
        gp = parent.get(p) if p else None
        for other in (p, gp):
            if other and other != "world":
                rs.add_exclude(bodyname1=other, bodyname2=b)


def _yaw_quat(yaw: float) -> list[float]:
    return [float(np.cos(yaw / 2)), 0.0, 0.0, float(np.sin(yaw / 2))]


def build_scene(cfg: SceneConfig) -> Scene:
    if not cfg.robots:
        raise ConfigError("scene: at least one robot is needed (task.scene.robots)")
    if len(cfg.robots) > len(_ROBOT_BITS):
        raise ConfigError(f"scene: at most {len(_ROBOT_BITS)} robots, got {len(cfg.robots)}")
    spec = mujoco.MjSpec()
    spec.modelname = "demobot"
    _set_physics(spec, cfg)
    world = spec.worldbody
    top = cfg.table_height
    world.add_light(pos=[0, 0, 3.0], dir=[0, 0, -1], diffuse=[0.8, 0.8, 0.8], castshadow=False)
    world.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3, 3, 0.05], contype=TABLE,
                   conaffinity=OBJECT, rgba=[0.8, 0.8, 0.8, 1])
    world.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, pos=[0, 0, top / 2],
                   size=[cfg.table_size[0] / 2, cfg.table_size[1] / 2, top / 2], contype=TABLE,
                   conaffinity=OBJECT | sum(_ROBOT_BITS), rgba=[0.55, 0.4, 0.3, 1])
    world.add_camera(name="front", pos=[1.3, 0.0, top + 0.6], xyaxes=[0, 1, 0, -0.42, 0, 0.91])

    chains = []
    for i, mount in enumerate(cfg.robots):
        urdf, names = compose_chain(mount.arm, mount.hand)
        rs = _robot_spec(urdf, names, mount.arm, mount.hand, _ROBOT_BITS[i], cfg)
        frame = world.add_frame(pos=[mount.base_pos[0], mount.base_pos[1], top + mount.base_pos[2]],
                                quat=_yaw_quat(mount.base_yaw))
        spec.attach(rs, frame=frame, prefix=f"{mount.name}/")
        chains.append((mount, names))
        for j in names.joints:
            eff = HANDS[mount.hand].effort if j in names.hand_joints else names.effort[j]
            act = spec.add_actuator(name=f"{mount.name}/{j}", target=f"{mount.name}/{j}",
                                    trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.set_to_motor()
            act.ctrllimited = True
            act.ctrlrange = [-eff, eff]

    assets = {}
    for o in cfg.objects:
        asset = make_object(o.name, o.shape, **o.params)
        assets[o.name] = asset
        pos = [o.pos[0], o.pos[1], top - asset.bottom + 1e-4]
        body = world.add_body(name=o.name, pos=pos, quat=_yaw_quat(o.yaw))
        if not o.fixed:
            body.add_freejoint(name=f"{o.name}/free")
        _add_object_geoms(spec, body, asset, cfg.visual)
        for k, kp in enumerate(asset.keypoints):
            body.add_site(name=f"{o.name}/kp{k}", pos=kp.tolist(), size=[0.004, 0, 0], group=4)

    _set_contacts(spec, cfg.physics)
    try:
        model = spec.compile()
    except ValueError as e:
        raise ConfigError(f"scene does not compile: {e}") from None
    info = _scene_info(model, cfg, chains, assets)
    spec.add_key(name="home", qpos=info.home_qpos.tolist())
    model = spec.compile()
    return Scene(model=model, spec=spec, info=info, config=cfg)


def _set_physics(spec: mujoco.MjSpec, cfg: SceneConfig) -> None:
    p, opt = cfg.physics, spec.option
    cones = {"elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC, "pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL}
    integrators = {"implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST, "euler": mujoco.mjtIntegrator.mjINT_EULER,
                   "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT}
    if p.cone not in cones:
        raise ConfigError(f"physics.cone: '{p.cone}' is not one of {sorted(cones)}")
    if p.integrator not in integrators:
        raise ConfigError(f"physics.integrator: '{p.integrator}' is not one of {sorted(integrators)}")
    if not p.timestep > 0:
        raise ConfigError(f"physics.timestep must be positive, got {p.timestep}")
    opt.timestep, opt.iterations, opt.ls_iterations, opt.impratio = p.timestep, p.iterations, p.ls_iterations, p.impratio
    opt.cone, opt.integrator = cones[p.cone], integrators[p.integrator]


# A robot collider's weight in MuJoCo's mix of a contact's two geoms' parameters (solmix): with
# physics.object_solref/solimp set, every contact a robot is in keeps the robot's (MuJoCo's default) softness.
_ROBOT_SOLMIX = 1e4


def _set_contacts(spec: mujoco.MjSpec, p) -> None:
    """physics.object_solref / object_solimp on the colliders of the objects and the table (and floor); the robots'
    colliders keep MuJoCo's defaults and, through solmix, set the parameters of every contact they are in."""
    ref, imp = p.object_solref, p.object_solimp
    if ref is not None:
        ref = [float(v) for v in ref]
        if len(ref) != 2 or ref[0] < 2 * p.timestep or ref[1] <= 0:
            raise ConfigError(f"physics.object_solref: [timeconst, dampratio] with timeconst >= 2 timesteps "
                              f"({2 * p.timestep} s; MuJoCo would raise it silently) and dampratio > 0, got {ref}")
    if imp is not None:
        imp = [float(v) for v in imp]
        if len(imp) != 3 or not 0 < imp[0] <= imp[1] < 1 or imp[2] <= 0:
            raise ConfigError(f"physics.object_solimp: [dmin, dmax, width] with 0 < dmin <= dmax < 1 and "
                              f"width > 0, got {imp}")
    if ref is None and imp is None:
        return
    for g in spec.geoms:
        if g.contype == 0 and g.conaffinity == 0:  # visual only
            continue
        if not g.contype & (TABLE | OBJECT):  # a robot's
            g.solmix = _ROBOT_SOLMIX
            continue
        if ref is not None:
            g.solref = ref
        if imp is not None:
            g.solimp = [*imp, *list(g.solimp)[3:]]  # midpoint and power as they were


def _id(model, kind, name: str) -> int:
    i = mujoco.mj_name2id(model, kind, name)
    if i < 0:
        raise ConfigError(f"scene: no {kind.name[5:].lower()} named '{name}'")
    return i


def _scene_info(model, cfg: SceneConfig, chains, assets) -> SceneInfo:
    J, B, A, S = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_ACTUATOR, mujoco.mjtObj.mjOBJ_SITE
    home_qpos = model.qpos0.copy()
    robots = []
    for mount, names in chains:
        pre = f"{mount.name}/"
        jids = [_id(model, J, pre + j) for j in names.joints]
        home = np.clip(np.array(home_posture(mount.arm, mount.hand)), model.jnt_range[jids, 0], model.jnt_range[jids, 1])
        qadr = model.jnt_qposadr[jids]
        home_qpos[qadr] = home
        robots.append(RobotInfo(
            name=mount.name, arm=mount.arm, hand=mount.hand, joint_names=[pre + j for j in names.joints],
            n_arm=len(names.arm_joints), qpos_adr=qadr, dof_adr=model.jnt_dofadr[jids],
            actuator_ids=np.array([_id(model, A, pre + j) for j in names.joints]),
            base_body=_id(model, B, pre + names.base_link), flange_body=_id(model, B, pre + names.flange),
            palm_body=_id(model, B, pre + names.palm),
            fingertip_bodies=np.array([_id(model, B, pre + t) for t in names.fingertips]), home=home,
        ))
    objects = []
    for o in cfg.objects:
        body = _id(model, B, o.name)
        jnt = model.body_jntadr[body]
        asset = assets[o.name]
        objects.append(ObjectInfo(
            name=o.name, body=body, qpos_adr=int(model.jnt_qposadr[jnt]) if jnt >= 0 else None,
            dof_adr=int(model.jnt_dofadr[jnt]) if jnt >= 0 else None,
            keypoint_sites=np.array([_id(model, S, f"{o.name}/kp{k}") for k in range(len(asset.keypoints))]),
            keypoints_local=asset.keypoints.copy(), axis_symmetric=asset.axis_symmetric,
            init_pos=model.body_pos[body].copy(), init_quat=model.body_quat[body].copy(),
            surface_points=np.asarray(trimesh.sample.sample_surface(asset.visual, SURFACE_SAMPLES, seed=0)[0]),
        ))
    # Per-actuator tables in actuator order, gathered from the chain specs.
    nu = model.nu
    kp, kd, eff, vel = (np.zeros(nu) for _ in range(4))
    for mount, names in chains:
        a, h = ARMS[mount.arm], HANDS[mount.hand]
        for k, j in enumerate(names.joints):
            i = _id(model, A, f"{mount.name}/{j}")
            is_hand = j in names.hand_joints
            kp[i] = h.kp if is_hand else a.kp[k]
            kd[i] = h.kd if is_hand else a.kd[k]
            eff[i] = model.actuator_ctrlrange[i, 1]
            vel[i] = names.velocity.get(j, np.inf)
    trn = model.actuator_trnid[:, 0]
    return SceneInfo(
        robots=robots, objects=objects, table_top=cfg.table_height, home_qpos=home_qpos,
        kp=kp, kd=kd, effort=eff, velocity=vel, joint_range=model.jnt_range[trn].copy(),
        actuator_qpos_adr=model.jnt_qposadr[trn].copy(), actuator_dof_adr=model.jnt_dofadr[trn].copy(),
    )
