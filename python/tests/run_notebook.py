# SPDX-License-Identifier: Apache-2.0
"""Executes a notebook top to bottom with Debian's nbclient (every cell must run without error) and writes the
executed copy beside the figures it saved. Usage: run_notebook.py NOTEBOOK OUT_DIR"""
import json
import os
import sys
import tempfile

path, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
os.environ["DUET_NOTEBOOK_OUT"] = out
# The kernel is this interpreter (Debian's, with numpy and the module's ABI), whatever python3 comes first on PATH.
spec = tempfile.mkdtemp(prefix="duet_kernel_")
os.makedirs(os.path.join(spec, "kernels", "python3"))
with open(os.path.join(spec, "kernels", "python3", "kernel.json"), "w") as f:
    json.dump({"argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"], "display_name": "Python 3",
               "language": "python"}, f)
os.environ["JUPYTER_PATH"] = spec + os.pathsep + os.environ.get("JUPYTER_PATH", "")

import nbclient  # noqa: E402
import nbformat  # noqa: E402
nb = nbformat.read(path, as_version=4)
nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": os.path.dirname(os.path.abspath(path))}}).execute()
nbformat.write(nb, os.path.join(out, os.path.basename(path)))
for f in ("workspace.png", "broom.png", "kuka_setpoint_q.png"):
    assert os.path.getsize(os.path.join(out, f)) > 1000, f
print("executed", path, "->", out)
