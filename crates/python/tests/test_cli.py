"""`run_scenario` against the `freeplay` program: every example of examples/ writes the files the
program writes (their saved SHA-256) byte for byte, bad scenarios the same problems, and the A1
flutter speed of the package is the program's."""

import hashlib
import json

import pytest

import freeplay_lco as fl
from freeplay_lco import _core
from conftest import EXAMPLES, ROOT

EXAMPLE_FILES = sorted(EXAMPLES.glob("*.json"))


def test_every_example_is_here():
    assert len(EXAMPLE_FILES) >= 10


def saved_outputs():
    """tests/golden/outputs.sha256: the SHA-256 of every file `freeplay run` writes for each
    example, saved by `cargo xtask golden --save` and checked against the program by
    `cargo xtask golden` and by the program's own example tests (crates/freeplay)."""
    saved = {}
    for line in (ROOT / "tests" / "golden" / "outputs.sha256").read_text().splitlines():
        digest, key = line.split(None, 1)
        scenario, name = key.split(":", 1)
        saved.setdefault(scenario, {})[name] = digest
    return saved


SAVED = saved_outputs()


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=[p.stem for p in EXAMPLE_FILES])
def test_run_scenario_writes_the_programs_files_byte_for_byte(path, tmp_path):
    # Against the program's saved outputs, not a second run of the program: the examples are
    # this suite's longest runs (issue 25), and the program's tests compare its own runs with
    # the same list.
    out = tmp_path / "py"
    text = _core.run_scenario(path.read_text(), str(out), base=str(path.parent))
    assert text == (out / "results.json").read_text()
    written = {
        str(f.relative_to(out)): hashlib.sha256(f.read_bytes()).hexdigest()
        for f in out.rglob("*")
        if f.is_file() and f.name != ".freeplay-output.json"
    }
    assert written == SAVED[f"examples/{path.name}"]


def test_run_scenario_takes_a_path_or_a_dict(freeplay, tmp_path):
    path = EXAMPLES / "a1-simulate.json"
    cli = json.loads(freeplay("run", path, "--out", tmp_path / "cli", "--json", "--quiet").stdout)
    assert fl.run_scenario(path) == cli
    assert fl.run_scenario(str(path)) == cli
    assert fl.run_scenario(json.loads(path.read_text())) == cli


def test_a1_flutter_speed_is_the_programs_bit_for_bit(freeplay):
    cli = json.loads(freeplay("run", EXAMPLES / "a1-flutter.json", "--json", "--quiet",
                              "--out", "/tmp/freeplay-lco-pytest-a1-flutter").stdout)
    speed = cli["analyses"][0]["result"]["flutter_speed_m_s"]
    assert fl.preset("A1").flutter(0.1, 80, 0.1).speed == speed
    assert 47.0 < speed < 47.2  # thesis Table 5: 47.09 m/s


BAD = {
    "version": 1,
    "airfoil": {"preset": "A1"},
    "nonlinearities": [{"kind": "freeplay", "dof": 2, "delta_left_deg": -0.5, "delta_right_deg": 0.5}],
    "analyses": [{"kind": "simulate", "speed_m_s": -3, "t_end_s": 20}, {"kind": "flutter", "v_min_m_s": 5, "v_max_m_s": 1}],
}


def test_scenario_error_lists_the_problems_the_program_prints(freeplay, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(BAD))
    p = freeplay("check", path, check=False)
    assert p.returncode == 2
    printed = [line[2:] for line in p.stderr.splitlines() if line.startswith("  ")]
    with pytest.raises(fl.ScenarioError) as e:
        fl.run_scenario(BAD, out=tmp_path / "out")
    assert [f"{a}: {b}" for a, b in e.value.problems] == printed
    assert len(e.value.problems) >= 3
    assert not (tmp_path / "out").exists()
    with pytest.raises(fl.ScenarioError) as e2:
        fl.check(path)
    assert e2.value.problems == e.value.problems
    # The JSON problems object of `check --json`.
    js = json.loads(freeplay("check", path, "--json", check=False).stdout)
    assert [(q["path"], q["message"]) for q in js["problems"]] == e.value.problems


def test_malformed_json_and_missing_file(tmp_path):
    with pytest.raises(fl.ScenarioError) as e:
        _core.run_scenario('{"version": 1, "airfoil": ')
    # serde names the field it was reading and where the text ended.
    assert e.value.problems == [("airfoil", "EOF while parsing a value at line 1 column 26")]
    with pytest.raises(FileNotFoundError):
        fl.run_scenario(tmp_path / "nope.json")


def test_model_error_for_a_section_no_model_can_be_built():
    # Valid fields, each in range, whose mass matrix is not positive definite (S_alpha² > m I_alpha).
    with pytest.raises(fl.ModelError) as e:
        fl.section(span=0.5, b=0.15, a=-0.4, c=0.6, m=7.5, i_alpha=0.001, i_beta=0.00036,
                   s_alpha=2.0, s_beta=0.011, k_h=2669.0, k_alpha=188.0, k_beta=4.0)
    assert isinstance(e.value, fl.ScenarioError) and e.value.problems
