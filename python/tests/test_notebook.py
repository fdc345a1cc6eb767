# SPDX-License-Identifier: MIT
# The example notebook runs from top to bottom (nbclient, or as a script without it).
import json
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

NOTEBOOK = os.path.join(SOURCE_DIR, "examples", "python", "tour.ipynb")


def test_the_tour_notebook_runs(tmp_path):
    try:
        import nbclient
        import nbformat
    except ImportError:
        nbclient = None
    env_note = {"LTSG_SOURCE_DIR": SOURCE_DIR}
    if nbclient is not None:
        nb = nbformat.read(NOTEBOOK, as_version=4)
        os.environ.update(env_note)  # the kernel inherits it, and PYTHONPATH
        client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                         resources={"metadata": {"path": str(tmp_path)}})
        client.execute()
        outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
        assert not [o for o in outputs if o.get("output_type") == "error"]
        text = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    else:  # no nbclient: the code cells as one script
        with open(NOTEBOOK, encoding="utf-8") as f:
            cells = json.load(f)["cells"]
        script = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
        r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                           cwd=tmp_path, env={**os.environ, **env_note}, check=False)
        assert r.returncode == 0, r.stderr
        text = r.stdout
    assert "ltsg  success" in text and "tsg   success" in text
    assert "tolerance 0.0001 s" in text
