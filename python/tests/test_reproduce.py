"""spacedyn.reproduce: the files `spacedyn reproduce --out DIR --no-plots` writes, byte for byte,
the same progress log, and the tool's error text on failure."""

import subprocess

import pytest

import spacedyn as sd

FILES = ["dls_q1.csv", "fig1_pinv.csv", "fig2_sc_pinv.csv", "fig3_sc_nsm_q1.csv",
         "fig4_sc_nsm_q2.csv", "fig5_sc_pinv_q2.csv", "index.html", "summary.json",
         "summary.md"]


def test_reproduce_equals_the_tool(cli_path, tmp_path):
    run = subprocess.run([cli_path, "reproduce", "--out", str(tmp_path / "cli"), "--no-plots"],
                         capture_output=True, text=True, timeout=300, check=False)
    assert run.returncode == 0, run.stderr
    log = sd.reproduce(tmp_path / "py")
    assert log == run.stderr + run.stdout.replace(str(tmp_path / "cli"), str(tmp_path / "py"))
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == FILES
    assert sorted(p.name for p in (tmp_path / "cli").iterdir()) == FILES
    for name in FILES:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_reproduce_failure_raises_the_tool_text(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory\n")
    with pytest.raises(sd.InputError, match="^spacedyn reproduce: error: filesystem error: cannot "
                       "create directories: Not a directory"):
        sd.reproduce(str(blocker / "out"))
    with pytest.raises(sd.InputError, match="--out DIR is required"):
        sd.reproduce("")
    with pytest.raises(TypeError):
        sd.reproduce(None)
