"""The showcase behind `make demo` runs end to end and writes real PNG figures."""
import fracpp.cli


def test_demo_writes_its_figures(tmp_path, capsys):
    assert fracpp.cli.main(["demo", "--out", str(tmp_path), "--no-lab"]) == 0
    printed = capsys.readouterr().out
    # The Oustaloup check value of issue 2 (alpha 0.5, N 2, band [0.01, 100]) is printed.
    assert "45.02266839 deg" in printed
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == ["frac_derivative.png", "mittag_leffler.png", "oustaloup_bode.png"]
    for p in tmp_path.glob("*.png"):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert p.stat().st_size > 10_000
