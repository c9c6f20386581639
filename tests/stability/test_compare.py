"""`drillstring compare` on data whose answer is known: a signal plus noise of known correlation,
a delayed copy, different sampling rates, out-of-band noise removed by the tool's filter."""
from __future__ import annotations

import csv

import numpy as np
import pytest
import xarray as xr

from drillstring.post.compare import G, compare, read_measured

FS = 1000.0


def signal_(t):
    """A whirl-like acceleration (m/s²): a few tones between 0.8 and 40 Hz."""
    return (2.0 * np.sin(2 * np.pi * 0.83 * t) + 1.5 * np.sin(2 * np.pi * 6.1 * t + 0.4)
            + 1.0 * np.sin(2 * np.pi * 17.3 * t + 1.1) + 0.6 * np.sin(2 * np.pi * 39.0 * t + 2.0))


def test_pearson_r_of_signal_plus_noise_of_known_correlation():
    rng = np.random.default_rng(1)
    t = np.arange(0, 20, 1 / FS)
    x = signal_(t)
    for rho in (0.6569, 0.6982, 0.9):
        sn = x.std() * np.sqrt(1 / rho ** 2 - 1)           # corr(x, x + n) = σx / √(σx² + σn²)
        y = x + rng.normal(scale=sn, size=t.size)
        r = compare(t, x, t, y)
        # sample r of N = 20 000 pairs: standard error (1 − ρ²)/√N ≈ 0.004; 4 of them
        assert abs(r["r"] - rho) <= 4 * (1 - rho ** 2) / np.sqrt(t.size)
        assert r["rms_sim"] == pytest.approx(x.std(), rel=1e-2)


def test_a_delayed_copy_is_found_at_its_lag():
    t = np.arange(0, 10, 1 / FS)
    lag = 0.123
    r = compare(t, signal_(t), t, signal_(t - lag), max_lag=0.5)
    assert r["lag_s"] == pytest.approx(-lag, abs=1 / FS) or r["lag_s"] == pytest.approx(lag, abs=1 / FS)
    assert r["r_best"] > 0.999 and r["r"] < 0.9


def test_resampling_and_the_tools_band_pass():
    rng = np.random.default_rng(2)
    t_meas = np.arange(0, 10, 1 / FS)                       # the tool at 1 kHz
    t_sim = np.arange(0, 10, 5e-3)                          # the model's 5 ms samples
    hf = 3.0 * np.sin(2 * np.pi * 70.0 * t_meas) + rng.normal(scale=0.5, size=t_meas.size)
    y = signal_(t_meas) + hf           # a 70 Hz tone above the tool's 60 Hz corner, below the anti-alias 80 Hz
    raw = compare(t_sim, signal_(t_sim), t_meas, y)
    filt = compare(t_sim, signal_(t_sim), t_meas, y, highpass=0.5, lowpass=60.0)
    assert raw["fs"] == pytest.approx(200.0) and raw["r"] < 0.75
    # resampled with its anti-alias filter (80 Hz) and band-passed at 60 Hz, the measured record
    # is the signal again: the white noise left in 0.5–60 Hz is 0.25 · 60/500 = 0.03 (m/s²)² against
    # the signal's 3.8, r ≈ 0.996
    assert filt["r"] > 0.99


def _results(path, t, acc_g):
    ds = xr.Dataset({"acc_lateral_g": (("time", "monitor"), acc_g[:, None]),
                     "acc_tangential_g": (("time", "monitor"), 0.5 * acc_g[:, None]),
                     "acc_axial_g": (("time", "monitor"), 0 * acc_g[:, None]),
                     "monitor_md": (("monitor",), np.array([640.0]))}, coords={"time": t})
    ds.attrs["case_json"] = "{}"
    ds.to_netcdf(path, engine="h5netcdf")
    return path


def test_compare_command_end_to_end(tmp_path, monkeypatch, capsys):
    import sys

    from drillstring.cli import main
    rng = np.random.default_rng(3)
    t = np.arange(0, 8, 5e-3)
    res = _results(tmp_path / "r.nc", t, signal_(t) / G)
    tm = np.arange(0, 8, 1e-3)
    meas = tmp_path / "m.csv"
    with meas.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time [s]", "radial [g]", "tangential [m/s2]"])
        for k, tt in enumerate(tm):
            w.writerow([f"{tt:.4f}", f"{(signal_(tt) + rng.normal(scale=1.0)) / G:.6f}", f"{0.5 * signal_(tt):.6f}"])
    assert set(read_measured(meas).channels) == {"radial", "tangential"}
    monkeypatch.setattr(sys, "argv", ["drillstring", "compare", str(res), str(meas), "-o", str(tmp_path / "c")])
    main_exit = None
    try:
        main()
    except SystemExit as e:
        main_exit = e.code
    assert main_exit in (None, 0), capsys.readouterr().err
    with (tmp_path / "c" / "compare.csv").open() as f:
        rows = {r["channel"]: r for r in csv.DictReader(f)}
    assert float(rows["tangential"]["pearson_r"]) > 0.999          # the same signal, converted from m/s²
    # 1 kHz white noise of variance 1 (m/s²)², resampled at 200 Hz after its 80 Hz anti-alias
    # filter: 80/500 of it is left
    rho = signal_(t).std() / np.sqrt(signal_(t).var() + 80 / 500)
    assert float(rows["radial"]["pearson_r"]) == pytest.approx(rho, abs=0.01)
    assert (tmp_path / "c" / "compare.png").stat().st_size > 0
    # a header without a unit: one line naming the column, exit 2
    bad = tmp_path / "bad.csv"
    bad.write_text("time [s],radial\n0,1\n1,2\n2,3\n")
    monkeypatch.setattr(sys, "argv", ["drillstring", "compare", str(res), str(bad)])
    with pytest.raises(SystemExit) as e:
        main()
    err = capsys.readouterr().err
    assert e.value.code == 2 and "column 2" in err, err
