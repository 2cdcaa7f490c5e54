"""``view`` (issue 28 items 3 and 4): the recording carries the layout made for the job (read
back from the .rrd's blueprint store: no viewer is ever started), its series their legend
names; a long bag shows progress; ``--spawn`` with a viewer that cannot start is an error
(exit 2), tried with a stand-in ``rerun`` that fails as a viewer without a display does."""
import contextlib
import io
import os
import socket
import stat

import pytest

from support import ROOT, cli_main

pytest.importorskip("rerun")
BAG = ROOT / "bags" / "oc4_demo_run"


def _by_entity(reader, store):
    out = {}
    for c in reader.stream(store=store).to_chunks():
        b = c.to_record_batch()
        row = {n: b.column(i).to_pylist()[0] for i, n in enumerate(b.schema.names) if ":" in n}
        out.setdefault(str(c.entity_path), {}).update(row)
    return out


@pytest.fixture(scope="module")
def rrd(tmp_path_factory):
    """The shipped demo bag viewed once, with a progress line a message: (rrd, exit, stderr)."""
    from mooring_ros.viz import rerun_view
    path = tmp_path_factory.mktemp("view") / "demo.rrd"
    every, rerun_view.PROGRESS_EVERY = rerun_view.PROGRESS_EVERY, 0.0
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            code = cli_main("view", BAG, "--save", path)
    finally:
        rerun_view.PROGRESS_EVERY = every
    return path, code, err.getvalue()


def _matches(query, path):
    """Whether an entity filter of a view (its ``ViewContents:query`` rules, ``+``/``-`` of
    exact paths and of ``/**`` subtrees with their root, the last that applies decides) takes
    ``path``."""
    take = False
    for rule in query:
        sign, pattern = rule.split(" ", 1) if rule[:1] in "+-" else ("+", rule)
        tree = pattern.endswith("/**") and (path == pattern[:-3] or
                                            path.startswith(pattern[:-2]))
        if pattern == path or tree:
            take = sign == "+"
    return take


def test_the_recording_opens_on_the_layout_made_for_the_job(rrd):
    from rerun.chunk import RrdReader
    path, code, _ = rrd
    assert code == 0
    reader = RrdReader(str(path))
    [store] = reader.blueprints()
    bp = _by_entity(reader, store)
    views = {k[len("/"):]: v for k, v in bp.items()
             if k.startswith("/view/") and "ViewBlueprint:space_origin" in v}
    containers = {k[len("/"):]: v for k, v in bp.items() if k.startswith("/container/")}

    def origin(item):
        return views[item]["ViewBlueprint:space_origin"][0]

    def kind(item):
        return views[item]["ViewBlueprint:class_identifier"][0]

    def query(item):
        return [r.replace("$origin", origin(item))
                for r in bp[f"/{item}/ViewContents"]["ViewContents:query"]]

    def leaves(item):
        if item in views:
            return [item]
        return [v for c in containers[item]["ContainerBlueprint:contents"] for v in leaves(c)]
    # the root: the 3D scene first, 3/5 of the width, beside the tabs
    [root] = [c for c in containers.values() if c.get("ContainerBlueprint:col_shares")]
    assert root["ContainerBlueprint:col_shares"] == [3.0, 2.0]
    scene = root["ContainerBlueprint:contents"][0]
    assert (origin(scene), kind(scene)) == ("/world", "3D")
    tabs = containers[root["ContainerBlueprint:contents"][1]]
    assert tabs["ContainerBlueprint:container_kind"] == [1]              # tabs
    loads, diag = tabs["ContainerBlueprint:contents"]
    assert tabs["ContainerBlueprint:active_tab"] == [loads]
    assert containers[loads]["ContainerBlueprint:display_name"] == ["loads and motion"]
    # tensions, the wrench (force and moment side by side: their scales differ 10-fold), DOFs
    assert [(origin(v), kind(v)) for v in leaves(loads)] == [
        ("/tension", "TimeSeries"), ("/wrench/force", "TimeSeries"),
        ("/wrench/moment", "TimeSeries"), ("/platform", "TimeSeries")]
    assert containers[diag]["ContainerBlueprint:display_name"] == ["diagnostics"]
    time_panel = bp["/time_panel"]
    assert time_panel["TimePanelBlueprint:timeline"] == ["time_from_start"]
    assert time_panel["TimePanelBlueprint:state"] == [2]                 # collapsed
    assert time_panel["TimePanelBlueprint:play_state"] == [3]            # following
    data = _by_entity(reader, reader.recordings()[0])
    # the diagnostics tab: every numeric /diagnostics value of the recording in exactly one of
    # its panels, but the fairlead tensions (the tension panel's), and no panel empty (but the
    # wave elevation's: this bag's sea is calm)
    panels = [v for v in leaves(diag) if kind(v) == "TimeSeries"]
    recorded = [e for e in data if e.startswith("/diagnostics/")]
    assert len(recorded) > 20
    for e in recorded:
        where = [v for v in panels if _matches(query(v), e)]
        assert len(where) == (0 if "/fairlead_tension." in e else 1), (e, where)
    assert "/wave_elevation" in [origin(v) for v in panels]
    for v in panels:
        assert origin(v) == "/wave_elevation" or any(_matches(query(v), e) for e in data), v
    # the series of the tension panel tell the lines apart
    assert data["/tension/line2/fairlead"]["SeriesLines:names"] == ["line2 fairlead"]
    assert data["/tension/line1/anchor"]["SeriesLines:names"] == ["line1 anchor"]
    assert data["/wrench/force/y"]["SeriesLines:names"] == ["force y"]
    assert data["/platform/pitch"]["SeriesLines:names"] == ["pitch"]
    for e in ("/world/lines/line1", "/world/fairlead_forces", "/world/seabed"):
        assert e in data, e
    # the line labels on the anchors, far apart (the fairleads' were on top of each other)
    assert data["/world/anchors"]["Points3D:labels"] == ["line1", "line2", "line3"]
    assert "Arrows3D:labels" not in data["/world/fairlead_forces"]


def test_view_shows_its_progress(rrd):
    path, code, err = rrd
    assert code == 0
    assert "view: t = 10.00 / 10.00 s (100 %)" in err
    assert "of 1659 messages" in err and err.endswith(f"view: 1659 messages -> {path}\n")


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _fake_viewer(tmp_path, code=3):
    exe = tmp_path / "rerun"
    exe.write_text(f"#!/bin/sh\necho 'Error: no display: cannot open a window' >&2\nexit {code}\n")
    exe.chmod(exe.stat().st_mode | stat.S_IEXEC)
    return exe


def test_a_viewer_that_does_not_start_is_an_error_naming_why(tmp_path):
    import rerun as rr
    from mooring_ros.viz.viewer import ViewerError, spawn_viewer
    exe = _fake_viewer(tmp_path)
    with pytest.raises(ViewerError, match=r"did not start: exited with status 3: Error: no "
                                          r"display: cannot open a window; use --save"):
        spawn_viewer(rr, port=_free_port(), timeout=20, executable=str(exe))


def test_view_spawn_exits_2_when_the_viewer_fails(tmp_path, monkeypatch, capsys):
    from mooring_ros.viz import viewer
    with socket.socket() as s:
        if s.connect_ex(("127.0.0.1", viewer.VIEWER_PORT)) == 0:
            pytest.skip("a Rerun viewer is listening on the default port")
    _fake_viewer(tmp_path)
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    assert cli_main("view", BAG, "--spawn") == 2
    err = capsys.readouterr().err
    assert "mooring_ros: error: --spawn: the Rerun viewer" in err and "status 3" in err
    assert "Traceback" not in err
