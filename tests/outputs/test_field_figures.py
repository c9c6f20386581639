"""Figures in field units (``--units field``): every axis in ft, in, klbf, ft·lbf, lbf/ft,
°/100 ft, with tick labels that are the plotted SI values converted by the exact factors, and
no SI unit left in a label, title, legend or note. Read from the matplotlib objects."""
import re
import warnings

import matplotlib
import numpy as np
import pytest

import output_cases as oc
from drillstring.display_units import display_units
from test_figures import _common, captured  # noqa: F401  (the fixture)

matplotlib.use("Agg")

FIELD = display_units("field")
# an SI unit in an axis label "(unit)" / "(unit, note)", or after a number in a text
SI_LABEL = re.compile(r"\((m|mm|kN|kN·m|N/m|N·m|N·m/m|MPa|°/30 m)(,[^()]*)?\)")
SI_TEXT = re.compile(r"\d (m|mm|kN|kN·m|N/m|MPa)\b(?! ?/)")
FIELD_UNITS = ("ft", "in", "klbf", "ft·lbf", "lbf/ft", "°/100 ft", "ksi", "ft·lbf/ft")


def _texts(fig):
    out = [fig.get_suptitle()] if hasattr(fig, "get_suptitle") else []
    out += [t.get_text() for t in fig.texts]
    for ax in fig.axes:
        out += [ax.get_title()] + [t.get_text() for t in ax.texts]
        leg = ax.get_legend()
        if leg is not None:
            out += [t.get_text() for t in leg.get_texts()]
    return out


def _check_field(name, fig, names=()):
    """``names``: texts taken from the case file as written (component names like '152.4 mm PDC bit')."""
    _common(name, fig)
    converted = 0
    for ax in fig.axes:
        for which in ("x", "y", "z"):
            axis = getattr(ax, f"{which}axis", None)
            if axis is None:
                continue
            label = axis.get_label().get_text()
            assert not SI_LABEL.search(label), f"{name}: SI unit in axis label {label!r}"
            fmt = axis.get_major_formatter()
            ratio = getattr(fmt, "ratio", None)
            if ratio is not None:
                converted += 1
                assert any(f"({u}" in label for u in FIELD_UNITS) or label.endswith(" per ft") or not label, label
                # a tick at a drawn (SI) value shows that value times the exact factor, at round numbers
                locs = [x for x in axis.get_majorticklocs()]
                shown = [float(fmt(x).replace("−", "-")) for x in locs]
                np.testing.assert_allclose(shown, np.asarray(locs) * ratio, rtol=1e-9, atol=1e-9)
                steps = np.diff(shown)
                if steps.size:
                    assert np.allclose(steps, steps[0]) and _round(abs(steps[0])), f"{name}: ticks {shown}"
    for t in _texts(fig):
        assert t in names or not SI_TEXT.search(t), f"{name}: SI unit in {t!r}"
    return converted


def _round(step):
    """1, 2, 2.5 or 5 times a power of ten."""
    m = step / 10 ** np.floor(np.log10(step))
    return any(abs(m - k) < 1e-6 for k in (1, 2, 2.5, 5, 10))


def _run(call):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return call()


def test_well_and_tnd_figures_in_field_units(tmp_path, captured):  # noqa: F811
    from drillstring.plots.well_figures import well_figures
    from drillstring.tnd import save_all
    case = oc.example("jinqian_511_7_h1")
    _run(lambda: well_figures(case, tmp_path / "w", FIELD))
    _run(lambda: save_all(oc.tnd(), tmp_path / "t", oc.broomstick(), title="test", units=FIELD))
    names = {p.label() for p in case.drillstring().components}
    for name, fig in captured.items():
        assert _check_field(name, fig, names) >= 1, name
    # geometry keeps its equal scale in feet
    ax = captured["plan_view.png"].axes[0]
    assert ax.get_aspect() == 1.0 and ax.get_xlabel() == "East (ft)"
    assert captured["dls.png"].axes[0].get_xlabel() == "DLS (°/100 ft)"
    assert captured["force_torque.png"].axes[0].get_xlabel() == "axial force (klbf, tension +)"
    assert captured["force_torque.png"].axes[1].get_xlabel() == "torque (ft·lbf)"
    # 1 ft = 0.3048 m exactly: the depth axis reads MD / 0.3048
    fmt = captured["side_force.png"].axes[0].yaxis.get_major_formatter()
    assert fmt.ratio == pytest.approx(1 / 0.3048, rel=1e-12)


def test_fe_figures_in_field_units(tmp_path, captured):  # noqa: F811
    from drillstring.fem.figures import modal_figures, static_figures
    _run(lambda: static_figures(oc.static(), tmp_path / "s", title="test", units=FIELD))
    _run(lambda: modal_figures(oc.modal(), tmp_path / "m", title="test", units=FIELD))
    for name, fig in captured.items():
        n = _check_field(name, fig)
        assert n >= (1 if name != "campbell.png" else 0), name     # Campbell: rpm and Hz in both systems
    assert all("lbf/ft" in ax.get_xlabel() for ax in captured["contact_force.png"].axes)
    assert "(in)" in captured["deflection.png"].axes[0].get_xlabel()


def test_transient_lumped_and_torsion_figures_in_field_units(tmp_path, captured):  # noqa: F811
    from drillstring.lumped import plot_lumped
    from drillstring.torsion.figures import plot_torsion
    from drillstring.transient.figures import plot_transient
    _run(lambda: plot_transient(oc.transient(), tmp_path / "t", units=FIELD))
    _run(lambda: plot_lumped(oc.lumped(), tmp_path / "l", units=FIELD))
    _run(lambda: plot_torsion(oc.torsion(), tmp_path / "q", units=FIELD))
    for name, fig in captured.items():
        assert _check_field(name, fig) >= 1, name
    for ax in captured["orbits.png"].axes:
        if ax.axison:
            assert ax.get_aspect() == 1.0 and "(in)" in ax.get_xlabel() and " ft" in ax.get_title()
    assert "klbf" in captured["lumped_bha.png"].get_suptitle()
