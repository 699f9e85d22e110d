"""The install rule of the Python package: `cmake --install BUILD --component python` into a
temporary prefix puts cpwalk (extension, __init__.py, qp.py, plot.py) under
PREFIX/CPWALK_PYTHON_INSTALL_DIR/cpwalk, where /usr/bin/python3 imports it and runs a controller
cycle and `-m cpwalk.plot`; with the default prefix that directory is on Debian python3's
sys.path. Run by ctest (python_install), which sets the CPWALK_* and CMAKE_COMMAND variables.
"""

import os
import subprocess
import sys

import pytest

BUILD_DIR = os.environ.get("CPWALK_BUILD_DIR")
CMAKE = os.environ.get("CMAKE_COMMAND", "cmake")
INSTALL_DIR = os.environ.get("CPWALK_PYTHON_INSTALL_DIR", "")
PREFIX = os.environ.get("CPWALK_INSTALL_PREFIX", "")

pytestmark = pytest.mark.skipif(not BUILD_DIR, reason="run by ctest (CPWALK_BUILD_DIR unset)")


def clean_env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env.update(extra)
    return env


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    prefix = tmp_path_factory.mktemp("prefix")
    r = subprocess.run([CMAKE, "--install", BUILD_DIR, "--prefix", str(prefix), "--component",
                        "python"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    site = prefix / INSTALL_DIR if not os.path.isabs(INSTALL_DIR) else INSTALL_DIR
    return prefix, site


def test_files_are_installed(installed):
    _, site = installed
    names = os.listdir(os.path.join(site, "cpwalk"))
    for f in ("__init__.py", "qp.py", "plot.py"):
        assert f in names
    assert any(n.startswith("_cpwalk.") and n.endswith(".so") for n in names), names


def test_installed_package_imports_and_runs(installed, tmp_path):
    _, site = installed
    code = (
        "import cpwalk, cpwalk.qp, os\n"
        "assert os.path.dirname(cpwalk.__file__) == os.path.join(%r, 'cpwalk'), cpwalk.__file__\n"
        "c = cpwalk.WalkingController()\n"
        "sim = cpwalk.LipmSimulator()\n"
        "out = c.step(sim.measure(), [0.1, 0.0, 0.0])\n"
        "assert out.status == cpwalk.CycleStatus.ok\n"
        "x, info = cpwalk.qp.solve([[2.0]], [-2.0])\n"
        "assert info['status'] == 'optimal' and abs(x[0] - 1.0) < 1e-12\n"
        "cpwalk.run_scenario({'duration': 2.0}, out=%r)\n"
        "print('ok')\n" % (str(site), str(tmp_path / "run"))
    )
    r = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True,
                       cwd=tmp_path, env=clean_env(PYTHONPATH=str(site)), timeout=300)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stdout + r.stderr
    r = subprocess.run(["/usr/bin/python3", "-m", "cpwalk.plot", str(tmp_path / "run")],
                       capture_output=True, text=True, cwd=tmp_path,
                       env=clean_env(PYTHONPATH=str(site)), timeout=300)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "run" / "footprints.png").exists()


def test_default_location_is_on_debian_python_path():
    if os.path.isabs(INSTALL_DIR) or PREFIX != "/usr/local":
        pytest.skip(f"configured for prefix {PREFIX}, install dir {INSTALL_DIR}")
    r = subprocess.run(["/usr/bin/python3", "-c", "import sys; print('\\n'.join(sys.path))"],
                       capture_output=True, text=True, env=clean_env(), cwd="/")
    assert os.path.join(PREFIX, INSTALL_DIR) in r.stdout.split("\n"), r.stdout
