"""``smclab run exo`` end to end, and its bad-argument handling."""

import json

from smclab.experiments.cli import main


def test_run_exo_writes_results(tmp_path):
    out = tmp_path / "exo"
    assert main(["run", "exo", "--controller", "pd", "--duration", "0.5", "--quiet",
                 "--out", str(out)]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["fell"] is False
    assert {"distance", "steps", "zmp_cop_gap_mean", "zmp_cop_gap_p95"} <= set(metrics)
    assert (out / "run.npz").is_file() and (out / "zmp.png").is_file()


def test_bad_gain_exits_2(tmp_path, capsys):
    assert main(["run", "exo", "--gain", "kp=-1", "--out", str(tmp_path)]) == 2
    assert "kp" in capsys.readouterr().err
