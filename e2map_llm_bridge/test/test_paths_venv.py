"""The nodes' ROS-free helpers: path parameters and the virtualenv on sys.path."""


def test_add_active_virtualenv(tmp_path):
    import sys

    from e2map_llm_bridge.venv import add_active_virtualenv

    sp = tmp_path / "lib" / ("python%d.%d" % sys.version_info[:2]) / "site-packages"
    sp.mkdir(parents=True)
    (sp / "e2map_venv_probe_mod.py").write_text("VALUE = 42\n")
    assert add_active_virtualenv({}) == ""
    try:
        assert add_active_virtualenv({"VIRTUAL_ENV": str(tmp_path)}) == str(sp)
        import e2map_venv_probe_mod

        assert e2map_venv_probe_mod.VALUE == 42
        assert add_active_virtualenv({"VIRTUAL_ENV": str(tmp_path)}) == ""  # already there
    finally:
        sys.path.remove(str(sp))


def test_resolve_path_prefers_existing_then_pwd(tmp_path, monkeypatch):
    from e2map_llm_bridge.paths import resolve_path

    launch_dir = tmp_path / "launch_dir"
    node_dir = tmp_path / "ros_home"
    (launch_dir / "maps" / "room").mkdir(parents=True)
    node_dir.mkdir()
    monkeypatch.chdir(node_dir)
    env = {"PWD": str(launch_dir)}
    assert resolve_path("", environ=env) == ""
    assert resolve_path("/abs/x", environ=env) == "/abs/x"
    assert resolve_path("maps/room", environ=env) == str(launch_dir / "maps" / "room")
    (node_dir / "here").mkdir()
    assert resolve_path("here", environ=env) == str(node_dir / "here")
    assert resolve_path("out/j.jsonl", must_exist=False, environ=env) == str(launch_dir / "out" / "j.jsonl")
    assert resolve_path("missing", environ=env) == str(node_dir / "missing")
