"""Figures: made without warnings, and with the properties issue 15 asks for, read from the
matplotlib objects (not pixels): depth axes run down, geometry at equal scale, one legend
entry per label, no offset text, nothing blank, contact force per length."""
import warnings

import matplotlib
import numpy as np
import pytest

import output_cases as oc

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402


@pytest.fixture
def captured(monkeypatch):
    """Figures "saved" while the test runs, kept instead of written (each is drawn once, by
    the checks); pyplot's close keeps them until the test ends."""
    figs = {}

    def savefig(self, fname, *a, **k):
        figs[str(fname).rsplit("/", 1)[-1]] = self

    real_close = plt.close
    monkeypatch.setattr(Figure, "savefig", savefig)
    monkeypatch.setattr(plt, "close", lambda *a, **k: None)
    monkeypatch.setitem(matplotlib.rcParams, "figure.max_open_warning", 0)   # they are kept on purpose
    yield figs
    real_close("all")


def _axes(fig):
    return [ax for ax in fig.axes if ax.get_label() != "<colorbar>" and ax.axison]


def _common(name, fig):
    """What every figure must satisfy."""
    fig.canvas.draw()
    for ax in _axes(fig):
        # nothing blank: a curve, a patch, an image, or a text saying why there is none
        assert ax.lines or ax.collections or ax.patches or ax.images or ax.texts, f"{name}: empty panel"
        for axis in (ax.xaxis, ax.yaxis):
            assert axis.get_offset_text().get_text() == "", f"{name}: offset text {axis.get_offset_text()}"
        leg = ax.get_legend()
        if leg is not None:
            labels = [t.get_text() for t in leg.get_texts()]
            assert len(labels) == len(set(labels)), f"{name}: duplicate legend entries {labels}"
            assert len(labels) <= 12, f"{name}: {len(labels)} legend entries"
            assert not any("_" in lab and " " not in lab and lab.islower() for lab in labels
                           if lab not in ("free",)), f"{name}: snake_case legend {labels}"
        ylab = ax.get_ylabel()
        if any(w in ylab for w in ("MD", "TVD", "depth")) and "3d" not in ax.name:
            assert ax.yaxis_inverted(), f"{name}: depth axis '{ylab}' not pointing down"


def _run(call):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return call()


def test_well_figures_equal_scale_and_depth_down(tmp_path, captured):
    from drillstring.plots.well_figures import well_figures
    for ex in ("jinqian_511_7_h1", "deepwater_riser"):     # a planar horizontal and a vertical well
        captured.clear()
        _run(lambda: well_figures(oc.example(ex), tmp_path / ex))
        for name, fig in captured.items():
            _common(name, fig)
        for name in ("plan_view.png", "vertical_section.png"):
            ax = captured[name].axes[0]
            assert ax.get_aspect() == 1.0, name
            (x0, x1), (y0, y1) = ax.get_xlim(), sorted(ax.get_ylim())
            assert x1 - x0 == pytest.approx(y1 - y0) and x1 - x0 >= 20.0, name   # >= 2 x 10 m, never ±0.04 m
        ax3 = captured["path_3d.png"].axes[0]
        spans = [abs(np.diff(lim)[0]) for lim in (ax3.get_xlim3d(), ax3.get_ylim3d(), ax3.get_zlim3d())]
        assert spans == pytest.approx([spans[0]] * 3)          # one scale on all three axes
        assert ax3.get_zlim3d()[0] > ax3.get_zlim3d()[1]       # TVD down
        # schematic: the bit and the stabilizer are drawn at a visible height
        for ax in captured["string_schematic.png"].axes:
            lo, hi = sorted(ax.get_ylim())
            heights = [p.get_height() for p in ax.patches]
            assert min(heights) >= 0.005 * (hi - lo) * 0.999


def test_tnd_figures(tmp_path, captured):
    from drillstring.tnd import save_all
    res, b = oc.tnd(), oc.broomstick()
    _run(lambda: save_all(res, tmp_path, b, title="test"))
    for name, fig in captured.items():
        _common(name, fig)
    leg = [t.get_text() for ax in captured["broomstick.png"].axes for lg in [ax.get_legend()] if lg
           for t in lg.get_texts()]
    assert "pick-up" in leg and "μ = 0.2" in leg and len(leg) == len(b.cases) + len(b.friction)
    # buckling limits: never drawn outside the visible compression side (no closed boxes)
    ax = captured["force_torque.png"].axes[0]
    lo = ax.get_xlim()[0]
    for line in ax.lines:
        if "limit" in line.get_label():
            x = np.asarray(line.get_xdata(), float)
            assert np.all(x[np.isfinite(x)] >= lo)


def test_side_force_of_a_vertical_well_says_why_it_is_zero(tmp_path, captured):
    from drillstring.tnd import evaluate_case, save_all
    _run(lambda: save_all(evaluate_case(oc.example("deepwater_riser"), spacing=10.0), tmp_path))
    texts = " ".join(t.get_text() for t in captured["side_force.png"].axes[0].texts)
    assert "zero" in texts and "vertical" in texts


def test_static_figures_depth_down_bha_panel_and_per_length(tmp_path, captured):
    from drillstring.fem.figures import static_figures
    res = oc.static()
    _run(lambda: static_figures(res, tmp_path, title="test"))
    for name, fig in captured.items():
        _common(name, fig)
    fig = captured["contact_force.png"]
    assert all("N/m" in ax.get_xlabel() for ax in fig.axes)
    assert [ax.get_title() for ax in fig.axes] == ["whole string", "BHA"]
    bha = fig.axes[1]
    assert max(bha.get_ylim()) == pytest.approx(res.node_md[-1])


def test_campbell_marks_orders_operating_speed_and_keeps_the_lines_in(tmp_path, captured):
    from drillstring.fem.figures import modal_figures
    res = oc.modal()
    _run(lambda: modal_figures(res, tmp_path, title="test"))
    for name, fig in captured.items():
        _common(name, fig)
    assert res.physical and res.critical      # the bent-motor BHA crosses 1x between 60 and 120 rpm
    ax = captured["campbell.png"].axes[0]
    assert ax.get_ylim()[1] >= res.rpm[-1] / 60           # the 1x line stays in the chart
    texts = [t.get_text() for t in ax.texts]
    assert any(t.startswith("1× spin") for t in texts) and any("operating" in t for t in texts)
    titles = [ax.get_title() for ax in captured["mode_shapes.png"].axes]
    assert any("mode 1" in t for t in titles) and not any(lab in "".join(titles) for lab in ("θx", " u ", " w "))


def test_modes_past_buckling_are_flagged_and_give_no_critical_speed(tmp_path, captured):
    from drillstring.fem.figures import modal_figures
    res = oc.modal("deepwater_riser")     # its static state is past buckling (the trial's 2.9 rpm)
    assert not res.physical and res.critical == []
    _run(lambda: modal_figures(res, tmp_path, title="riser"))
    assert any("NOT physical" in t.get_text() for t in captured["campbell.png"].axes[0].texts)


def test_mode_tracking_follows_shapes_not_frequency_order():
    from drillstring.fem.modal import track_modes
    rng = np.random.default_rng(1)
    phi = np.linalg.qr(rng.standard_normal((20, 3)))[0]
    om0 = np.array([1.0, 2.0, 3.0])
    om1 = np.array([1.5, 2.2, 2.6])       # modes 2 and 3 crossed: shapes come in swapped order
    perms, macs = track_modes([om0, om1], [phi, phi[:, [0, 2, 1]]])
    assert list(perms[1]) == [0, 2, 1] and np.allclose(macs[1], 1.0)


def test_transient_lumped_and_torsion_figures(tmp_path, captured):
    from drillstring.lumped import plot_lumped
    from drillstring.torsion.figures import plot_torsion
    from drillstring.transient.figures import plot_transient
    _run(lambda: plot_transient(oc.transient(), tmp_path / "t"))
    _run(lambda: plot_lumped(oc.lumped(), tmp_path / "l"))
    _run(lambda: plot_torsion(oc.torsion(), tmp_path / "q"))
    for name, fig in captured.items():
        _common(name, fig)
    for ax in captured["orbits.png"].axes:
        if ax.axison:
            assert ax.get_aspect() == 1.0 and "MD" in ax.get_title() and "node" not in ax.get_title()
            assert "mm" in ax.get_xlabel()
    orbit = captured["lumped_bha.png"].axes[0]
    assert orbit.get_aspect() == 1.0 and "right side" in orbit.get_xlabel() and "mm" in orbit.get_xlabel()
    assert "PZ5" in captured["lumped_bha.png"].get_suptitle()
    ax = captured["speed_profile.png"].axes[0]
    t = oc.torsion()["profile_time"].values
    if "time" in ax.get_xlabel():
        assert ax.get_xlim() == pytest.approx((t[0], t[-1]))
    else:
        assert ax.yaxis_inverted() and "rpm" in ax.get_xlabel()


def test_buckling_is_found_whatever_the_number_of_modes():
    """The dacite string with its WOB is past buckling (2 negative eigenvalues of K); 6 modes
    from a Lanczos solve near 0 do not reach them, the inertia count does."""
    res = oc.modal("wellbore_stability_dacite")   # 6 modes
    assert not res.physical and res.attrs["unstable_modes"] >= 2 and res.critical == []
