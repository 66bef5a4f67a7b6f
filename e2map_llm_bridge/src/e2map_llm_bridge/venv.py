"""Make the activated virtualenv's packages importable in nodes run by Debian's python3.

catkin runs the nodes with PYTHON_EXECUTABLE (/usr/bin/python3, which rospy and catkin
need), so PyPI-only packages installed in the stack's virtualenv (openai, onnxruntime,
tokenizers, the MiniLM model) would be invisible to them. When a virtualenv is active
($VIRTUAL_ENV, e.g. after `source $(make -s env)`), its site-packages directory is added
to sys.path after the system ones, so Debian's builds (numpy, cv2) keep precedence.
"""

import glob
import os
import site
import sys


def add_active_virtualenv(environ=None):
    """Add $VIRTUAL_ENV's site-packages for this Python version; returns the directory
    added, or "" if there is no active virtualenv or it is already on the path."""
    env = os.environ if environ is None else environ
    venv = env.get("VIRTUAL_ENV", "")
    if not venv or os.path.realpath(sys.prefix) == os.path.realpath(venv):
        return ""
    pattern = os.path.join(venv, "lib", "python%d.%d" % sys.version_info[:2], "site-packages")
    for d in glob.glob(pattern):
        if d not in sys.path:
            site.addsitedir(d)
            return d
    return ""
