"""``mooring_ros view``: a bag as a Rerun recording on the bag's own time.

Two timelines: ``bag_time``, the messages' stamps as absolute timestamps (epoch stamps show as
dates, a simulation starting at 0 as 1970-01-01), and ``time_from_start``, a duration from the
first message of the bag. Entities:

- ``world/lines/<line>``: the line as segments coloured by tension (blue 0 to red at twice the
  largest static fairlead tension), from ``/mooring/nodes``;
- ``world/anchors`` (labelled with their lines), ``world/fairleads``: points;
  ``world/seabed``: a flat box at z = -depth (depth from the config recorded in the bag, else
  the lowest node);
- ``world/fairlead_forces``: the force of each line on the platform
  (``/mooring/fairlead_force/<line>``, world axes) as an arrow from its fairlead, drawn
  ``FORCE_ARROW`` of the scene's size long for the largest first force (the same scale
  throughout the recording);
- ``world/platform``: the platform transform from the motion topic;
- ``platform/<dof>``: the six DOFs of the motion topic as time series (surge, sway, heave in
  m; roll, pitch, yaw in rad, R = Rz(yaw) Ry(pitch) Rx(roll) as the configs);
- ``wrench/force/{x,y,z}`` (N), ``wrench/moment/{x,y,z}`` (N m): ``/mooring/wrench`` as
  published, in its ``frame_id``'s axes (platform axes by default, world with
  ``wrench_axes: world``), which ``wrench/axes`` states;
- ``tension/<line>/fairlead``, ``tension/<line>/anchor``: scalar time series (N);
- ``diagnostics/<key>``: the numeric values of ``/diagnostics`` (real-time factor, step time,
  rejected inputs);
- the series of several lines or parts carry their legend names (``line2 fairlead``,
  ``force x``, ``surge``), and the recording its layout (:mod:`.blueprint`: the 3D scene
  large, a panel of every line end's tension, one of the wrench, one of the platform's DOFs,
  the diagnostics together in a tab);
- ``world/rods``: the rods as cylinders (rerun's Cylinders3D) from the CYLINDER markers of
  ``/mooring/markers`` (namespace ``rods``; every ``markers_every``-th tick), and
  ``world/rod_axes``: each rod's nodes as a polyline (the rods' rows of ``/mooring/nodes``,
  every tick);
- ``world/bodies/<body>``: each free body's frame (a transform with its axes drawn) from
  ``/mooring/bodies/<body>/odom``;
- ``world/sea_surface``: the free surface (points on a grid over the moorings) at each
  ``/mooring/wave_elevation`` message, from the sea state recorded in the bag
  (``sea_state.json``: its wave components), and ``wave_elevation``: the elevation above the
  platform origin (m).

Only consumes messages: the bag is the single source; nothing here recomputes physics.
"""
from __future__ import annotations

import numpy as np
import yaml

from ..core.kinematics import DOFS, euler_from_quaternion
from ..bag import SEA_ATTACHMENT, BagError, ReadReport, read_attachment, read_messages
from ..bag.topics import MOTION_TYPES
from ..io.message_fields import cloud_to_array, tension_rgb

FORCE_ARROW = 0.15     # arrow length of the largest first fairlead force, fraction of the scene
ARROW_RADIUS = 0.01    # the force arrows' radius, fraction of the scene (the lines': 0.004)
PROGRESS_EVERY = 1.0   # s of wall time between view's progress lines
BODY_AXES = 0.05       # axis length of a free body's frame, fraction of the scene
CYLINDER = 3           # visualization_msgs/Marker CYLINDER


def colours(x: np.ndarray) -> np.ndarray:
    """RGBA uint8 of the markers' tension colour scale (message_fields.tension_rgb)."""
    rgb = np.rint(255 * tension_rgb(x))
    return np.c_[rgb, np.full(len(rgb), 255)].astype(np.uint8)


class RerunLogger:
    """Logs mooring messages to Rerun: used on a bag by :func:`view` and live by mooring_node
    (parameter ``rerun``). Topics are the node's (``/mooring/...``, the motion topic)."""

    def __init__(self, rr, names=None, depth=None, sea=None, layout: bool = True):
        self.rr, self.names, self.depth, self.sea = rr, names, depth, sea
        if layout:                        # the viewer opens on the layout made for the job
            from .blueprint import send_blueprint
            send_blueprint(rr, names)
        self.named: set[str] = set()      # series given their legend names
        self.extent = None
        self.t_first = None
        self.t_scale = None
        self.seabed_done = False
        self.start_ns: int | None = None
        self.forces: dict[str, tuple[int, list[float]]] = {}
        self.f_scale = None
        self.wrench_frame = None
        self.size = None                  # the scene's size (m): the lines' x extent

    def log(self, topic: str, typ: str, msg, t_ns: int) -> None:
        rr = self.rr
        stamp = getattr(getattr(msg, "header", None), "stamp", None)
        ns = stamp.sec * 1_000_000_000 + stamp.nanosec if stamp is not None else int(t_ns)
        if self.start_ns is None:
            self.start_ns = ns
        rr.set_time("bag_time", timestamp=np.datetime64(ns, "ns"))
        rr.set_time("time_from_start", duration=np.timedelta64(ns - self.start_ns, "ns"))
        if topic == "/mooring/tensions":
            if self.names is None:
                self.names = msg.layout.dim[0].label.split(":", 1)[1].split(",")
            d = np.asarray(msg.data).reshape(-1, 2)
            for name, (tf, ta) in zip(self.names, d):
                for end, v in (("fairlead", tf), ("anchor", ta)):
                    self._series(f"tension/{name}/{end}", f"{name} {end}")
                    rr.log(f"tension/{name}/{end}", rr.Scalars(float(v)))
        elif topic == "/mooring/nodes":
            self._nodes(cloud_to_array(msg), ns)
        elif topic == "/mooring/wave_elevation":
            rr.log("wave_elevation", rr.Scalars(float(msg.point.z)))
            if self.sea is not None and self.sea.has_waves and None not in (self.extent,
                                                                            self.t_first):
                from ..core.waves import surface_grid
                c, half = self.extent
                rr.log("world/sea_surface", rr.Points3D(
                    surface_grid(self.sea, c, half, (ns - self.t_first) * 1e-9),
                    colors=[[60, 140, 220]], radii=0.004 * half))
        elif topic == "/mooring/wrench":
            w = msg.wrench
            if msg.header.frame_id != self.wrench_frame:
                self.wrench_frame = msg.header.frame_id
                rr.log("wrench/axes", rr.TextDocument(
                    f"/mooring/wrench in the axes of frame '{self.wrench_frame}'; moment about "
                    "the platform origin"))
            for part, v in (("force", w.force), ("moment", w.torque)):
                for axis in "xyz":
                    self._series(f"wrench/{part}/{axis}", f"{part} {axis}")
                    rr.log(f"wrench/{part}/{axis}", rr.Scalars(float(getattr(v, axis))))
        elif topic == "/mooring/markers":
            self._rods(msg.markers)
        elif topic.startswith("/mooring/bodies/") and typ.endswith("Odometry"):
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            rr.log(f"world/bodies/{msg.child_frame_id or topic.split('/')[3]}",
                   rr.Transform3D(translation=[p.x, p.y, p.z],
                                  quaternion=rr.Quaternion(xyzw=[q.x, q.y, q.z, q.w])),
                   rr.TransformAxes3D(axis_length=BODY_AXES * (self.size or 1.0)))
        elif topic.startswith("/mooring/fairlead_force/"):
            v = msg.vector
            self.forces[topic.rsplit("/", 1)[1]] = (ns, [v.x, v.y, v.z])
        elif typ in MOTION_TYPES:
            if self.t_first is None:
                self.t_first = ns     # the sea's time zero: the first input (first state)
            pose = msg.pose.pose if typ.endswith("Odometry") else msg.pose
            p, q = pose.position, pose.orientation
            rr.log("world/platform", rr.Transform3D(
                translation=[p.x, p.y, p.z], quaternion=rr.Quaternion(xyzw=[q.x, q.y, q.z, q.w])))
            for dof, v in zip(DOFS, [p.x, p.y, p.z] + euler(q.x, q.y, q.z, q.w)):
                self._series(f"platform/{dof}", dof)
                rr.log(f"platform/{dof}", rr.Scalars(float(v)))
        elif topic == "/diagnostics":
            for st in msg.status:
                for kv in st.values:
                    try:
                        v = float(kv.value)
                    except ValueError:
                        continue
                    if np.isfinite(v):
                        rr.log(f"diagnostics/{kv.key}", rr.Scalars(v))

    def _series(self, path: str, name: str) -> None:
        """A series' legend name (once, static): the panels that hold several lines' series
        tell them apart (the last path part alone, ``fairlead``, is every line's)."""
        if path not in self.named:
            self.named.add(path)
            self.rr.log(path, self.rr.SeriesLines(names=name), static=True)

    def _arrows(self, fairleads: dict[str, np.ndarray], ns: int, size: float) -> None:
        """The fairlead forces of this stamp as arrows from their fairleads."""
        now = [(n, self.forces[n][1]) for n in fairleads
               if n in self.forces and self.forces[n][0] == ns]
        if not now:
            return
        vec = np.array([f for _, f in now], dtype=float)
        if self.f_scale is None:
            self.f_scale = FORCE_ARROW * size / max(float(np.max(np.linalg.norm(vec, axis=1))),
                                                    1e-9)
        # thicker than the lines they lie along (a line pulls along its own tangent), unlabelled:
        # the fairleads of a platform are too close together for labels (the anchors carry them)
        self.rr.log("world/fairlead_forces", self.rr.Arrows3D(
            origins=[fairleads[n] for n, _ in now], vectors=vec * self.f_scale,
            radii=ARROW_RADIUS * size, colors=[[230, 60, 200]]))

    def _rods(self, markers) -> None:
        """The rods' CYLINDER markers as Cylinders3D (none: nothing logged)."""
        rods = [m for m in markers if m.ns == "rods" and m.type == CYLINDER]
        if not rods:
            return
        pos = [[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in rods]
        quat = [self.rr.Quaternion(xyzw=[m.pose.orientation.x, m.pose.orientation.y,
                                         m.pose.orientation.z, m.pose.orientation.w])
                for m in rods]
        self.rr.log("world/rods", self.rr.Cylinders3D(
            centers=pos, quaternions=quat, lengths=[m.scale.z for m in rods],
            radii=[0.5 * m.scale.x for m in rods],
            colors=[[round(255 * m.color.r), round(255 * m.color.g), round(255 * m.color.b)]
                    for m in rods]))

    def _nodes(self, pts, ns: int) -> None:
        rr = self.rr
        if self.names:            # rows after the lines' (line >= number of lines): rods
            rod = pts["line"] >= len(self.names)
            if rod.any():
                self._rod_axes(pts[rod])
                pts = pts[~rod]
        xyz = np.c_[pts["x"], pts["y"], pts["z"]].astype(float)
        if self.t_scale is None:
            self.t_scale = 2.0 * max(float(np.max(pts["tension"])), 1e-9)
        size = max(1.0, float(np.ptp(xyz[:, 0])))
        self.size = size
        if self.extent is None:
            self.extent = (xyz[:, :2].mean(axis=0), 0.6 * float(np.max(np.ptp(xyz[:, :2], 0))))
        firsts, lasts, fairleads = [], [], {}
        for j in np.unique(pts["line"]):
            idx = np.nonzero(pts["line"] == j)[0]
            seg = np.stack([xyz[idx[:-1]], xyz[idx[1:]]], axis=1)
            ten = 0.5 * (pts["tension"][idx[:-1]] + pts["tension"][idx[1:]])
            label = self.names[j] if self.names and j < len(self.names) else f"line{j + 1}"
            rr.log(f"world/lines/{label}", rr.LineStrips3D(
                seg, colors=colours(ten / self.t_scale), radii=0.004 * size))
            firsts.append(xyz[idx[0]])
            lasts.append(xyz[idx[-1]])
            fairleads[label] = xyz[idx[-1]]
        self._arrows(fairleads, ns, size)
        rr.log("world/anchors", rr.Points3D(firsts, colors=[[235, 110, 50]], radii=0.01 * size,
                                            labels=list(fairleads)))
        rr.log("world/fairleads", rr.Points3D(lasts, colors=[[255, 200, 0]], radii=0.01 * size))
        if not self.seabed_done:
            c = xyz.mean(axis=0)
            half = 0.6 * np.ptp(xyz[:, :2], axis=0) + 1.0
            if callable(self.depth):            # bathymetry: the bed's elevation z(x, y)
                verts, tris = seabed_mesh(self.depth, c, half)
                rr.log("world/seabed", rr.Mesh3D(vertex_positions=verts, triangle_indices=tris,
                                                 vertex_colors=[[194, 178, 128]] * len(verts)),
                       static=True)
            else:
                z = -self.depth if self.depth is not None else float(np.min(xyz[:, 2]))
                rr.log("world/seabed", rr.Boxes3D(centers=[[c[0], c[1], z]],
                                                  half_sizes=[[half[0], half[1], 0.0]],
                                                  colors=[[194, 178, 128]]), static=True)
            self.seabed_done = True

    def _rod_axes(self, pts) -> None:
        """The rods' rows of a node cloud as one polyline per rod."""
        xyz = np.c_[pts["x"], pts["y"], pts["z"]].astype(float)
        strips = [xyz[pts["line"] == j] for j in np.unique(pts["line"])]
        self.rr.log("world/rod_axes", self.rr.LineStrips3D(
            strips, colors=[[150, 150, 160]], radii=0.002 * (self.size or 1.0)))


def seabed_mesh(bed_z, centre, half, n: int = 21) -> tuple[np.ndarray, np.ndarray]:
    """The seabed z = bed_z(x, y) over the box ``centre`` +- ``half`` (x, y) as an n x n grid:
    vertices (n^2, 3) and triangles (2 (n - 1)^2, 3) (vertex indices)."""
    x = np.linspace(centre[0] - half[0], centre[0] + half[0], n)
    y = np.linspace(centre[1] - half[1], centre[1] + half[1], n)
    X, Y = np.meshgrid(x, y, indexing="ij")
    verts = np.column_stack([X.ravel(), Y.ravel(), np.asarray(bed_z(X, Y)).ravel()])
    i, j = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="ij")
    a = (i * n + j).ravel()
    tris = np.concatenate([np.column_stack([a, a + n, a + 1]),
                           np.column_stack([a + 1, a + n, a + n + 1])])
    return verts, tris


def euler(x: float, y: float, z: float, w: float) -> list[float]:
    """roll, pitch, yaw (rad) of a quaternion, R = Rz(yaw) Ry(pitch) Rx(roll) (REP-103)."""
    return euler_from_quaternion([x, y, z, w])


def config_names_depth(text: bytes | str | None, source: str = "mooring_config.yaml"):
    """Line names and water depth of a config's YAML (or MoorDyn) text (validated as the loader
    does; a MoorDyn file that cannot be read without its folder: None, None); on a seabed with
    bathymetry the depth is its elevation query ``cfg.bed_z`` (x, y) -> z."""
    from ..core import config as cfgmod, moordyn_file
    from ..core.schema import MooringInputError
    if not text:
        return None, None
    try:
        if isinstance(text, bytes):
            text = text.decode("utf-8")
        if moordyn_file.looks_like_moordyn(text):     # a MoorDyn file the node ran
            try:
                cfg = cfgmod.from_dict(moordyn_file.parse(text, source).config, source)
            except MooringInputError:     # (its tables' files are not in the bag)
                try:                      # lines with rods or free bodies (issue 23)
                    cfg = cfgmod.from_dict(moordyn_file.parse(text, source, rigid=True)
                                           .config, source)
                except MooringInputError:
                    return None, None
        else:
            cfg = cfgmod.from_dict(yaml.safe_load(text), source)
    except UnicodeDecodeError:
        raise cfgmod.ConfigError(f"{source}: not UTF-8 text") from None
    except yaml.YAMLError as exc:
        raise cfgmod.ConfigError(f"{source}: not valid YAML: {exc}") from None
    from ..core.plausibility import bed_of
    return [ln.name for ln in cfg.lines], bed_of(cfg) or cfg.environment.depth


def recorded_sea(bag):
    """The sea state recorded in a bag (sea_state.json), or None."""
    import json

    from ..core.waves import sea_from_description
    data = read_attachment(bag, SEA_ATTACHMENT)
    return sea_from_description(json.loads(data)) if data else None


def view(bag, save: str | None = None, spawn: bool = False,
         skip_bad_chunks: bool = False, progress: bool = True) -> int:
    """Write ``bag`` as a Rerun recording to ``save`` (or a spawned viewer: one that does not
    start raises :class:`~mooring_ros.viz.viewer.ViewerError`), with the layout of
    :mod:`.blueprint`; a progress line on stderr at most once a second (a long bag). A bag
    that cannot be read, holds no messages or carries an invalid config raises (no .rrd is
    left)."""
    import sys
    from pathlib import Path

    import rerun as rr

    from ..core.config import ConfigError
    try:
        names, depth = config_names_depth(read_attachment(bag, "mooring_config.yaml"))
    except ConfigError as exc:
        raise ConfigError(f"bag: the mooring config attached to {str(bag)!r} is invalid: "
                          f"{exc}") from None
    from ..io.results import Progress
    from .viewer import bag_span, spawn_viewer
    rr.init("mooring_ros", spawn=False)
    if save:
        Path(save).parent.mkdir(parents=True, exist_ok=True)
        rr.save(save)
    elif spawn:
        spawn_viewer(rr)         # an error (exit 2) if the viewer does not start
    logger = RerunLogger(rr, names, depth, sea=recorded_sea(bag))
    report = ReadReport()
    count = 0
    span = bag_span(bag)
    progress = (Progress("view", span[2], every=PROGRESS_EVERY, start=span[1],
                         enabled=progress) if span else None)
    try:
        for topic, typ, t_ns, msg in read_messages(bag, skip_bad_chunks=skip_bad_chunks,
                                                   report=report):
            logger.log(topic, typ, msg, t_ns)
            count += 1
            if progress is not None:
                progress.update(t_ns * 1e-9, lambda: f"{count} of {span[0]} messages")
        if count == 0:
            raise BagError(f"bag: {str(bag)!r} holds no messages: nothing to view")
    except BaseException:
        rr.disconnect()
        if save:
            Path(save).unlink(missing_ok=True)
        raise
    rr.disconnect()          # flush everything to the file or viewer before returning
    if progress is not None and progress.last > progress.t0:
        progress.finish(span[2])       # the line was shown: complete it
    for w in report.warnings():
        print(f"view: {w}", file=sys.stderr)
    print(f"view: {count} messages" + (f" -> {save}" if save else ""), file=sys.stderr)
    return 0
