"""Build the Franka Panda as an `mujoco.MjSpec` and compose it into a scene spec.

Two robot kinds share one `RobotInfo` description:

- ``"ours"``: the primitive-geom Panda shipped in ``assets/panda/panda.xml``.
- ``"menagerie"``: MuJoCo Menagerie's ``franka_emika_panda/panda.xml`` from a user-given folder; the
  ``tcp`` site (hand frame + 0.1034 m along z) is added to its ``hand`` body programmatically.

Typical use::

    robot_spec, info = load_robot("ours")
    scene = mujoco.MjSpec()            # ... floor, table, objects ...
    info = attach_robot(scene, robot_spec, info, pos=(0, 0, 0))
    model = scene.compile(); data = mujoco.MjData(model)
    set_home(model, data, info)

All names in the `RobotInfo` returned by `attach_robot` are the final names in the compiled model
(attach prefixes every robot element with ``prefix``, default ``"panda/"``).
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple, Sequence

import mujoco
import numpy as np

from sim2d3d.paths import assets_dir
from sim2d3d.robot.look import apply_look, check_look, resolve_look

ROBOT_KINDS = ("ours", "menagerie")

TCP_OFFSET = 0.1034  # hand frame -> point between the fingertip pads, along hand z [m]
HOME_KEY = "home"  # the robot MJCF's keyframe that defines the home pose (arm 1-7, fingers 1-2)
GRIPPER_CLOSED_CTRL = 0.0
GRIPPER_OPEN_CTRL = 255.0
DEFAULT_PREFIX = "panda/"
JOINT_VEL_LIMITS = (2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61)  # [rad/s] Franka datasheet, joints 1-7
REACH_RADIUS_M = 0.855  # [m] conservative reach sphere around the shoulder (joint 2)
RETREAT_POSITION = (0.35, 0.0, 0.45)  # [m] TCP pose out of the camera's way after a skill


class RobotInfo(NamedTuple):
    """Names and constants of one robot instance (names are final model names)."""

    kind: str  # "ours" | "menagerie"
    arm_joints: tuple[str, ...]  # joint1..joint7 (prefixed)
    finger_joints: tuple[str, str]  # finger_joint1, finger_joint2
    arm_actuators: tuple[str, ...]  # actuator1..actuator7 (position servos, ctrl = joint target)
    gripper_actuator: str  # actuator8 (tendon `split`)
    gripper_ctrl_range: tuple[float, float]  # (closed, open) = (0, 255)
    tcp_site: str  # site between the fingertips; its z axis is the approach direction
    home_arm_qpos: np.ndarray  # (7,) read-only
    home_finger_qpos: tuple[float, float]  # (0.04, 0.04)
    geom_groups: tuple[int, int]  # (visual, collision) = (2, 3)
    root_body: str  # link0 (prefixed)
    hand_body: str  # hand (prefixed)
    prefix: str  # "" before attach_robot, the attach prefix afterwards
    source: str  # path of the robot MJCF file
    joint_vel_limits: tuple[float, ...] = JOINT_VEL_LIMITS  # [rad/s] arm joints 1-7
    reach_radius_m: float = REACH_RADIUS_M  # [m] around the shoulder joint's anchor
    retreat_position: tuple[float, float, float] = RETREAT_POSITION  # [m] world TCP position

    def with_prefix(self, prefix: str) -> "RobotInfo":
        """Same robot with `prefix` prepended to every name (applied to unprefixed names)."""
        if self.prefix:
            raise ValueError(f"RobotInfo already carries prefix {self.prefix!r}")
        p = prefix
        return self._replace(
            arm_joints=tuple(p + n for n in self.arm_joints),
            finger_joints=tuple(p + n for n in self.finger_joints),
            arm_actuators=tuple(p + n for n in self.arm_actuators),
            gripper_actuator=p + self.gripper_actuator,
            tcp_site=p + self.tcp_site,
            root_body=p + self.root_body,
            hand_body=p + self.hand_body,
            prefix=prefix,
        )


def home_qpos(spec: mujoco.MjSpec, source: Path | str = "") -> np.ndarray:
    """The robot's home pose, (9,) = 7 arm joints + 2 fingers, from its `home` keyframe: the one
    place the pose is written (the MJCF), so both robot kinds and every tool agree."""
    for key in spec.keys:
        if key.name == HOME_KEY:
            q = np.asarray(key.qpos, dtype=float)
            if q.shape != (9,):
                raise ValueError(f"{source}: keyframe {HOME_KEY!r} has {q.size} qpos values, expected 9 (arm + fingers)")
            return q
    raise ValueError(f"{source}: no keyframe named {HOME_KEY!r} (the home pose of the robot)")


def _base_info(kind: str, source: Path, home_q: np.ndarray) -> RobotInfo:
    home = np.array(home_q[:7], dtype=float)
    home.setflags(write=False)
    return RobotInfo(
        kind=kind,
        arm_joints=tuple(f"joint{i}" for i in range(1, 8)),
        finger_joints=("finger_joint1", "finger_joint2"),
        arm_actuators=tuple(f"actuator{i}" for i in range(1, 8)),
        gripper_actuator="actuator8",
        gripper_ctrl_range=(GRIPPER_CLOSED_CTRL, GRIPPER_OPEN_CTRL),
        tcp_site="tcp",
        home_arm_qpos=home,
        home_finger_qpos=(float(home_q[7]), float(home_q[8])),
        geom_groups=(2, 3),
        root_body="link0",
        hand_body="hand",
        prefix="",
        source=str(source),
    )


def robot_xml_path(kind: str = "ours", path: str | Path | None = None) -> Path:
    """MJCF file of robot `kind` ("ours": assets/panda/panda.xml; "menagerie": `path`/panda.xml)."""
    if kind not in ROBOT_KINDS:
        raise ValueError(f"robot kind {kind!r} not one of {ROBOT_KINDS}")
    if kind == "ours":
        xml = Path(path) if path is not None else assets_dir() / "panda" / "panda.xml"
        if xml.is_dir():
            xml = xml / "panda.xml"
    else:
        if path is None:
            raise ValueError(
                "robot kind 'menagerie' needs path=DIR, the folder holding menagerie's "
                "franka_emika_panda/panda.xml"
            )
        xml = Path(path)
        if xml.is_dir():
            xml = xml / "panda.xml"
    if not xml.is_file():
        raise FileNotFoundError(f"robot kind {kind!r}: MJCF file {str(xml)!r} not found")
    if xml.suffix.lower() != ".xml":  # MuJoCo would guess a decoder for it and print a warning of its own
        raise FileNotFoundError(f"robot kind {kind!r}: {str(xml)!r} is not an MJCF .xml file")
    return xml


def load_robot(
    kind: str = "ours", path: str | Path | None = None, *, gravcomp: bool = True, look: str = "auto"
) -> tuple[mujoco.MjSpec, RobotInfo]:
    """Load robot `kind` as a fresh `MjSpec` plus its (unprefixed) `RobotInfo`.

    gravcomp: set ``gravcomp=1`` on every robot body (gravity compensated as a passive force, as the
        real Franka controller does); the published PD gains alone sag by several mm under gravity.
    look: how `ours` is drawn (`sim2d3d.robot.look.ROBOT_LOOKS`: "auto" = "shells" for `ours`,
        "plain" primitives or "shells"); visual geoms only. Menagerie's robot has its own meshes: only
        "auto" / "plain" apply to it.
    """
    requested = check_look(look)
    look = resolve_look(kind, requested)
    if kind != "ours" and look != "plain":
        raise ValueError(f"robot look {look!r} is for robot kind 'ours'; {kind!r} is drawn as it comes (plain)")
    xml = robot_xml_path(kind, path)
    if kind != "ours":  # its meshes are files the spec refers to: parsed afresh each time
        return _load(kind, xml, gravcomp, look)
    stat = xml.stat()
    key = (kind, str(xml.resolve()), stat.st_mtime_ns, stat.st_size, bool(gravcomp), look)
    if key not in _LOADED:
        while len(_LOADED) >= MAX_LOADED:
            _LOADED.pop(next(iter(_LOADED)))
        _LOADED[key] = _load(kind, xml, gravcomp, look)
    spec, info = _LOADED[key]
    return spec.copy(), info  # info is immutable (its home_arm_qpos read-only)


MAX_LOADED = 8
"""Robots (kind, file, gravcomp, look) whose loaded spec a process keeps."""

_LOADED: dict[tuple, tuple[mujoco.MjSpec, RobotInfo]] = {}
"""This process's loaded specs of our Panda (its shells are generated in code, in-memory assets), never handed
out themselves: `load_robot` returns a copy (parsing the MJCF and generating the shells took ~45 ms a
build, a copy takes ~0.3 ms and compiles to the same model)."""


def _load(kind: str, xml: Path, gravcomp: bool, look: str) -> tuple[mujoco.MjSpec, RobotInfo]:
    """The robot of `xml` parsed, checked, drawn with `look` and gravity compensated as asked."""
    spec = mujoco.MjSpec.from_file(str(xml))
    info = _base_info(kind, xml, home_qpos(spec, xml))
    try:
        root = spec.body(info.root_body)
        hand = spec.body(info.hand_body)
    except Exception:  # pragma: no cover - depends on the mujoco version's lookup behaviour
        root = hand = None
    if root is None or hand is None:
        raise ValueError(f"{xml}: expected bodies {info.root_body!r} and {info.hand_body!r}")
    if kind == "menagerie":
        if spec.site(info.tcp_site) is None:
            hand.add_site(name=info.tcp_site, pos=[0.0, 0.0, TCP_OFFSET], group=4, size=[0.004, 0, 0])
    if spec.site(info.tcp_site) is None:
        raise ValueError(f"{xml}: no site {info.tcp_site!r}")
    _check_names(spec, info, xml)
    apply_look(spec, look)
    if gravcomp:
        for body in _subtree(root):
            body.gravcomp = 1.0
    return spec, info


def _subtree(body: mujoco.MjsBody) -> list[mujoco.MjsBody]:
    out = [body]
    for child in body.bodies:
        out.extend(_subtree(child))
    return out


def _check_names(spec: mujoco.MjSpec, info: RobotInfo, xml: Path) -> None:
    missing = [n for n in info.arm_joints + info.finger_joints if spec.joint(n) is None]
    missing += [n for n in info.arm_actuators + (info.gripper_actuator,) if spec.actuator(n) is None]
    if missing:
        raise ValueError(f"{xml}: missing robot elements {missing}")


def _sync_options(scene: mujoco.MjSpec, robot: mujoco.MjSpec) -> None:
    """Make the robot's <option> equal to the scene's so attach reports no conflict.

    The robot's stiff PD actuators need an implicit integrator: a scene left on Euler is switched to
    the robot's (implicitfast). Every other option is the scene's.
    """
    euler = mujoco.mjtIntegrator.mjINT_EULER
    if scene.option.integrator == euler and robot.option.integrator != euler:
        scene.option.integrator = robot.option.integrator
    for name in dir(robot.option):
        if name.startswith("_"):
            continue
        try:
            sv = getattr(scene.option, name)
            rv = getattr(robot.option, name)
        except Exception:
            continue
        if callable(sv):
            continue
        try:
            differ = not np.array_equal(np.asarray(sv), np.asarray(rv))
        except Exception:
            continue
        if differ:
            try:
                setattr(robot.option, name, sv)
            except Exception:
                pass


def attach_robot(
    scene_spec: mujoco.MjSpec,
    robot_spec: mujoco.MjSpec,
    info: RobotInfo,
    pos: Sequence[float] = (0.0, 0.0, 0.0),
    quat: Sequence[float] = (1.0, 0.0, 0.0, 0.0),
    *,
    prefix: str = DEFAULT_PREFIX,
    parent_body: str | None = None,
) -> RobotInfo:
    """Attach the robot (its `root_body` subtree) to `scene_spec` at `pos`/`quat` (w x y z).

    Keyframes, default classes, tendon, equality, contact excludes and actuators come along, all
    renamed with `prefix` (the robot's ``home`` key becomes ``prefix + "home"``, sized to the whole
    scene). Returns the `RobotInfo` with final (prefixed) names. A `robot_spec` can be attached once;
    load a fresh one for a second robot. `prefix` must be non-empty: an empty prefix makes MuJoCo
    warn and risks name clashes with the scene.
    """
    if not prefix:
        raise ValueError("prefix must be a non-empty string (e.g. 'panda/')")
    if info.prefix:
        raise ValueError(f"info already has prefix {info.prefix!r}; pass the unprefixed RobotInfo")
    pos = np.asarray(pos, dtype=float).reshape(3)
    quat = np.asarray(quat, dtype=float).reshape(4)
    if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(quat)) and np.linalg.norm(quat) > 0):
        raise ValueError(f"invalid robot base pose pos={pos}, quat={quat}")
    parent = scene_spec.worldbody if parent_body is None else scene_spec.body(parent_body)
    if parent is None:
        raise ValueError(f"scene has no body {parent_body!r}")
    _sync_options(scene_spec, robot_spec)
    frame = parent.add_frame(pos=pos, quat=quat / np.linalg.norm(quat))
    frame.attach_body(robot_spec.body(info.root_body), prefix, "")
    scene_spec.assets.update(robot_spec.assets)  # its in-memory mesh files (library.mesh_assets), named by content
    return info.with_prefix(prefix)


def require_names(model: mujoco.MjModel, info: RobotInfo) -> None:
    """Raise ValueError naming every joint, actuator, site or body of `info` that `model` lacks
    (a wrong `RobotInfo` is a code bug, not an episode outcome)."""
    kinds = (
        (mujoco.mjtObj.mjOBJ_JOINT, "joint", info.arm_joints + tuple(info.finger_joints)),
        (mujoco.mjtObj.mjOBJ_ACTUATOR, "actuator", info.arm_actuators + (info.gripper_actuator,)),
        (mujoco.mjtObj.mjOBJ_SITE, "site", (info.tcp_site,)),
        (mujoco.mjtObj.mjOBJ_BODY, "body", (info.root_body, info.hand_body)),
    )
    missing = [f"{kind} {n!r}" for obj, kind, names in kinds for n in names if mujoco.mj_name2id(model, obj, n) < 0]
    if missing:
        raise ValueError(f"RobotInfo names not in the model: {', '.join(missing)}")
    if len(info.joint_vel_limits) != len(info.arm_joints):
        raise ValueError(
            f"RobotInfo.joint_vel_limits has {len(info.joint_vel_limits)} entries for "
            f"{len(info.arm_joints)} arm joints"
        )


def _ids(model: mujoco.MjModel, info: RobotInfo):
    jq = [model.jnt_qposadr[model.joint(n).id] for n in info.arm_joints]
    jv = [model.jnt_dofadr[model.joint(n).id] for n in info.arm_joints]
    fq = [model.jnt_qposadr[model.joint(n).id] for n in info.finger_joints]
    fv = [model.jnt_dofadr[model.joint(n).id] for n in info.finger_joints]
    au = [model.actuator(n).id for n in info.arm_actuators]
    gu = model.actuator(info.gripper_actuator).id
    return np.array(jq), np.array(jv), np.array(fq), np.array(fv), np.array(au), gu


def set_home(model: mujoco.MjModel, data: mujoco.MjData, info: RobotInfo) -> None:
    """Put arm + fingers at home (qpos, zero qvel) and ctrl at home, by NAME; then mj_forward.

    Leaves every other joint (free objects added by the scene) as it is.
    """
    jq, jv, fq, fv, au, gu = _ids(model, info)
    data.qpos[jq] = info.home_arm_qpos
    data.qpos[fq] = info.home_finger_qpos
    data.qvel[jv] = 0.0
    data.qvel[fv] = 0.0
    data.ctrl[au] = info.home_arm_qpos
    data.ctrl[gu] = info.gripper_ctrl_range[1]
    if model.na:
        data.act[:] = 0.0
    mujoco.mj_forward(model, data)


def arm_qpos(model: mujoco.MjModel, data: mujoco.MjData, info: RobotInfo) -> np.ndarray:
    """Current arm joint positions (7,) read by name."""
    return data.qpos[_ids(model, info)[0]].copy()
