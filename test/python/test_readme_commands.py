"""The README's commands, run as written (each briefly, on a private ROS master), so they cannot
rot: every line of the "Quick start" and "Simulation and mapping" code blocks is taken from
README.md itself. A roslaunch line must come up (its nodes advertise what they should) and
stay up; a rosservice or CLI line must succeed. rviz:=true stays as written, on a private
virtual display (Xvfb, from tools/apt-packages.txt): rviz must start, stay up, and every topic
its config subscribes to must have a publisher in that launch, so what a user watches is not
an empty display. Without Xvfb, rviz:=true becomes rviz:=false. Everything else is the
README's text.

Needs the built workspace (make build: it also builds the sample room's E2Map) and takes
about two minutes; set E2MAP_SKIP_README_TEST=1 to skip it in a quick local run.
"""

import os
import re
import shlex
import shutil
import signal
import socket
import subprocess
import time
import xmlrpc.client

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
README = os.path.join(ROOT, "README.md")

pytestmark = pytest.mark.skipif(os.environ.get("E2MAP_SKIP_README_TEST") == "1", reason="E2MAP_SKIP_README_TEST=1")

#: what each README launch file must bring up (a service, a topic or a node name), and in time
LAUNCH_READY = {
    "launch/e2map_server.launch": ("service", "/e2map_server/update_emotion"),
    "launch/navigation.launch": ("topic", "/move_base/status"),
    "launch/demo.launch": ("topic", "/e2map/reflection"),
    "launch/sim.launch": ("topic", "/scan"),
    "launch/mapping.launch": ("service", "/map_builder/save"),
    "launch/sim_demo.launch": ("topic", "/eval_runner/markers"),
}

#: launch files that run a job and end by themselves (exit status 0) once it is done
FINITE = {"launch/sim_demo.launch"}


def section_commands(title):
    """The non-comment lines of the bash blocks of the section ``## title``, in order."""
    with open(README) as fh:
        text = fh.read()
    start = text.index("\n## " + title) + 4
    end = text.find("\n## ", start)
    blocks = re.findall(r"```bash\n(.*?)```", text[start : end if end > 0 else len(text)], re.S)
    lines = []
    for line in "".join(blocks).splitlines():
        line = line.split("  #")[0].strip() if not line.lstrip().startswith("#") else ""
        if line:
            lines.append(line)
    return lines


def _free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


@pytest.fixture()
def display():
    """A private Xvfb display (":N"), or None when Xvfb is not installed."""
    if shutil.which("Xvfb") is None:
        yield None
        return
    read_fd, write_fd = os.pipe()
    xvfb = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
        pass_fds=(write_fd,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    os.close(write_fd)
    with os.fdopen(read_fd) as fh:
        number = fh.readline().strip()
    assert number.isdigit(), "Xvfb did not report a display number"
    yield ":" + number
    xvfb.terminate()
    xvfb.wait(timeout=20)


@pytest.fixture()
def master(tmp_path, display):
    env = dict(os.environ)
    if display is not None:
        env["DISPLAY"] = display
    port = _free_port()
    env.update(ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1", ROS_HOME=str(tmp_path / "ros"))
    env.pop("ROS_HOSTNAME", None)
    core = subprocess.Popen(
        ["roscore", "-p", str(port)],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    deadline = time.time() + 30
    while subprocess.run(["rosnode", "list"], env=env, capture_output=True).returncode != 0:
        assert time.time() < deadline, "roscore did not come up"
        time.sleep(0.5)
    yield env
    os.killpg(core.pid, signal.SIGINT)
    core.wait(timeout=20)


def _ready(kind, name, env):
    cmd = ["rosservice", "list"] if kind == "service" else ["rostopic", "list"]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True).stdout.split()
    return name in out


class Launch(object):
    def __init__(self, line, env, log):
        args = shlex.split(line)
        if not env.get("DISPLAY"):
            args = [a if a != "rviz:=true" else "rviz:=false" for a in args]
        self.rviz = "rviz:=true" in args
        self.line = line
        self.log = open(log, "w")
        self.proc = subprocess.Popen(
            args, cwd=ROOT, env=env, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True
        )

    def stop(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
        self.log.close()


def _start_launch(line, env, tmp_path, timeout=90.0):
    """Start a README roslaunch line and wait until it is up (LAUNCH_READY) and stays up."""
    launch_file = next(a for a in shlex.split(line) if a.endswith(".launch"))
    kind, name = LAUNCH_READY[launch_file]
    log = str(tmp_path / (os.path.basename(launch_file) + ".log"))
    launch = Launch(line, env, log)
    deadline = time.time() + timeout
    try:
        while not _ready(kind, name, env):
            assert launch.proc.poll() is None, "%r exited early:\n%s" % (line, open(log).read()[-3000:])
            assert time.time() < deadline, "%r: no %s %s after %.0f s" % (line, kind, name, timeout)
            time.sleep(1.0)
        if launch.rviz:
            _check_rviz_topics(line, env, deadline + 30.0)
        time.sleep(3.0)
        rc = launch.proc.poll()
        assert rc is None or (rc == 0 and launch_file in FINITE), "%r died:\n%s" % (line, open(log).read()[-3000:])
    except AssertionError:
        launch.stop()
        raise
    return launch


def _graph(env):
    """(publishers, subscribers) of the master: {topic: [node, ...]}."""
    code, msg, (pubs, subs, _) = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"]).getSystemState("/readme_test")
    assert code == 1, msg
    return dict(pubs), dict(subs)


def _check_rviz_topics(line, env, deadline):
    """rviz is up and every topic it subscribes to (its config's enabled displays) has a publisher."""
    while True:
        pubs, subs = _graph(env)
        watched = sorted(t for t, nodes in subs.items() if "/rviz" in nodes and t not in ("/tf", "/tf_static"))
        # rviz's Map display also listens to <topic>_updates; a map that is only ever republished
        # whole has no publisher there, and the display still shows it.
        unfed = [
            t for t in watched if not pubs.get(t) and not (t.endswith("_updates") and pubs.get(t[: -len("_updates")]))
        ]
        if watched and not unfed:
            return
        assert time.time() < deadline, "%r: rviz subscribes to %s; no publisher for %s" % (line, watched, unfed)
        time.sleep(1.0)


def run_section(lines, env, tmp_path, timeout):
    """Each roslaunch line stays up (as in its own terminal) until the next roslaunch line; the
    other lines run against it and must succeed."""
    current = None
    try:
        for line in lines:
            if line.startswith("make demo") or line.startswith("make test") or line.startswith("source "):
                continue  # what this test itself runs inside
            if line.startswith("roslaunch"):
                if current is not None:
                    current.stop()
                current = _start_launch(line, env, tmp_path, timeout)
                continue
            res = _run_shell(line, env)
            if line.startswith("rosservice call"):
                assert "success: True" in res.stdout, res.stdout
    finally:
        if current is not None:
            current.stop()


def _run_shell(line, env, timeout=600):
    res = subprocess.run(
        line, shell=True, cwd=ROOT, env=env, capture_output=True, text=True, timeout=timeout, executable="/bin/bash"
    )
    assert res.returncode == 0, "%r failed (%d):\n%s\n%s" % (
        line,
        res.returncode,
        res.stdout[-2000:],
        res.stderr[-3000:],
    )
    return res


def test_quick_start_commands_work_as_written(master, tmp_path):
    lines = section_commands("Quick start (Debian 12)")
    assert any(line.startswith("roslaunch launch/demo.launch") for line in lines)
    run_section(lines, master, tmp_path, timeout=90.0)


def test_simulation_and_mapping_commands_work_as_written(master, tmp_path):
    lines = section_commands("Simulation and mapping")
    assert any(line.startswith("make map-sim") for line in lines)
    run_section(lines, master, tmp_path, timeout=120.0)


def test_evaluation_launch_lines_work_as_written(master, tmp_path):
    """The Evaluation section's roslaunch lines (its make eval lines are the evaluation itself,
    run by make eval, not here)."""
    lines = [
        line
        for line in section_commands("Evaluation: the paper's Table II in the simulator")
        if line.startswith("roslaunch")
    ]
    assert any("sim_demo.launch rviz:=true" in line for line in lines)
    run_section(lines, master, tmp_path, timeout=120.0)
