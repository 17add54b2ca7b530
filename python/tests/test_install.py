# `cmake --install` puts the package where Debian's python3 imports it, with
# the image I/O module it opens beside the extension.
import os
import subprocess
import sys

import pytest


def test_the_installed_package_imports_and_reads_images(tmp_path):
    build = os.environ["SHADEDIFF_BUILD_DIR"]
    site = os.environ["SHADEDIFF_PYTHON_SITE"]
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True,
                   capture_output=True)
    package = prefix / site / "shadediff"
    assert (package / "libshadediff_imageio.so").is_file()
    script = (
        "import shadediff as s, sys\n"
        "f = s.render('teapot', renderer='raster', size=(32, 24))\n"
        "f.save('t.png')\n"
        "g = s.load('t.png')\n"  # PNG is read through the image I/O module
        "print(s.__file__, f.colour.shape, g.colour.shape)\n")
    env = {k: v for k, v in os.environ.items() if not k.startswith("SHADEDIFF")}
    env["PYTHONPATH"] = str(prefix / site)
    p = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=env,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith(str(package)) and "(24, 32, 4) (24, 32, 4)" in p.stdout


def test_the_default_prefix_is_on_debians_path():
    # Installed under /usr/local (CMake's default prefix), the package needs
    # no PYTHONPATH: Debian's interpreter reads that site folder.
    if sys.executable != "/usr/bin/python3" and not sys.executable.startswith("/usr/bin/python3"):
        pytest.skip("not Debian's interpreter")
    site = os.environ["SHADEDIFF_PYTHON_SITE"]
    if site.startswith("/"):
        pytest.skip("an absolute SHADEDIFF_PYTHON_INSTALL_DIR")
    assert os.path.join("/usr/local", site) in sys.path
