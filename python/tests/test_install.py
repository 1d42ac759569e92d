"""`cmake --install` puts an importable package under the prefix, where Debian's python3 looks
(<prefix>/lib/python3.11/dist-packages: for the prefixes /usr/local and /usr, on its path)."""
import os
import subprocess
import sys

from conftest import BUILD_DIR, require

CHECK = """
import sys, numpy as np, neuroshard as ns
assert ns.__file__.startswith(sys.argv[1]), ns.__file__
net = ns.Partition(0.1, 1)
src = net.add_population(ns.SpikeListSource, "src", 2, times_ms=[1.0, 2.0], sources=[0, 1])
lif = net.add_population(ns.LifCurr, "lif", 2, v_thresh_mv=-64.9)
net.connect(src, lif, "i_syn", ns.OneToOne(5.0))
counts = net.monitor_spike_counts(src)
net.run(10)
print(ns.__version__, counts.total())
"""


def test_installed_package_imports(tmp_path):
    build = require(BUILD_DIR, "the build tree")
    prefix = tmp_path / "prefix"
    # The package's own component: the rest of the tree is the installed C++ package's test.
    cmake = os.environ.get("NEUROSHARD_CMAKE", "cmake")
    install = subprocess.run([cmake, "--install", str(build), "--prefix", str(prefix), "--component", "python"],
                             capture_output=True, text=True)
    assert install.returncode == 0, f"cmake --install failed:\n{install.stderr[-2000:]}"
    site = prefix / os.environ["NEUROSHARD_PYTHON_INSTALL_DIR"]
    assert (site / "neuroshard" / "__init__.py").exists()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    run = subprocess.run([sys.executable, "-c", CHECK, str(site)], capture_output=True, text=True, env=env,
                         cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    version, spikes = run.stdout.split()
    assert version and int(spikes) == 2
