"""cpwalk.tuning (the figures and table of docs/tuning.md) in its quick mode."""

import os

import pytest

import cpwalk
from cpwalk import tuning


def test_data_files_are_found():
    assert os.path.isfile(cpwalk.find_data_file("scenarios/table1.yaml"))
    assert cpwalk.find_data_file("no/such/file.yaml") == ""
    assert all(os.path.isdir(d) for d in cpwalk.data_search_path())


@pytest.mark.parametrize("name", ["cp_tracking", "max_forward"])
def test_experiment_changes_the_measured_behaviour(name):
    exp = next(e for e in tuning.EXPERIMENTS if e["name"] == name)
    rows = tuning.run_experiment(exp, quick=True)
    assert [v for v, _, _ in rows] == exp["quick"]
    for _, log, m in rows:
        assert len(log["t"]) > 100
        for k, v in m.items():
            if k != "fell":
                assert v == v and abs(v) < 1e6, (k, v)  # finite
    (_, _, a), (_, _, b) = rows
    if name == "cp_tracking":
        # a 5x stiffer CP tracking lets the push move the CP less, using more of the sole
        assert not a["fell"] and not b["fell"]
        assert b["cp_peak"] < a["cp_peak"]
        assert b["zmp_excursion"] > a["zmp_excursion"]
    else:
        # a 14 N·s forward push: recovered with the default 0.15 m bound, a fall with 0.06 m, where
        # the adjusted step is held at the bound
        assert not a["fell"] and b["fell"]
        assert b["step_adjust"] <= 0.06 + 1e-6 < a["step_adjust"]


def test_main_writes_figures_and_table(tmp_path):
    assert tuning.main([str(tmp_path), "--quick", "--only", "zmp_variation"]) == 0
    assert (tmp_path / "tuning_zmp_variation.png").stat().st_size > 10000
    table = (tmp_path / "tuning.md").read_text(encoding="utf-8")
    assert "controller.weights.zmp_variation" in table
    assert table.count("\n| 0.2 |") == 1 and table.count("\n| 2 |") == 1
