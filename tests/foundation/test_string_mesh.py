"""String properties along MD and the mesh."""
from pathlib import Path

import numpy as np
import pytest

from drillstring.case import load_case
from drillstring.mesh import build_mesh
from drillstring.string.components import ComponentSpec
from drillstring.string.drillstring import DrillString

ROOT = Path(__file__).resolve().parents[2]
JINQIAN = ROOT / "examples" / "jinqian_511_7_h1" / "case.toml"


def test_buoyed_weight_of_the_validation_pipe():
    # validation README §2: 5 in x 4.276 in pipe, steel 7850, mud 1200 kg/m3 -> 221.92 N/m
    pipe = ComponentSpec(kind="drill_pipe", od="127.0 mm", id="108.61 mm", length="fill", rho=7850.0)
    ds = DrillString([pipe], bit_md=3000.0)
    w = ds.buoyed_weight([10.0, 2999.0], mud_density=1200.0)
    np.testing.assert_allclose(w, 221.92, atol=0.01)  # printed to 0.01 N/m


def test_section_properties_closed_form():
    c = ComponentSpec(kind="drill_collar", od="6.5 in", id="2.8125 in", length="30 m")
    od, id_ = 6.5 * 0.0254, 2.8125 * 0.0254
    assert c.area == pytest.approx(np.pi / 4 * (od**2 - id_**2))
    assert c.inertia == pytest.approx(np.pi / 64 * (od**4 - id_**4))
    E, G, rho = c.material
    assert G == pytest.approx(E / (2 * 1.3))  # steel default nu = 0.3
    assert c.computed_linear_mass == pytest.approx(rho * c.area)


def test_tool_joints_raise_mass_and_contact_diameter():
    dp = ComponentSpec(kind="drill_pipe", od="5 in", id="4.276 in", tool_joint_od="6.625 in",
                       tool_joint_id="3.25 in", tool_joint_length="1.3 ft", joint_length="31 ft", length="fill")
    body = 7850 * dp.area
    assert dp.computed_linear_mass > body
    # body plus the tool joints' extra steel averaged over a joint (upsets are not modelled:
    # that is why catalogue entries carry the API adjusted weight instead)
    i = 0.0254
    extra = np.pi / 4 * ((6.625 * i) ** 2 - (3.25 * i) ** 2 - (5 * i) ** 2 + (4.276 * i) ** 2)
    assert dp.computed_linear_mass == pytest.approx(body + 7850 * extra * 1.3 / 31, rel=1e-12)
    assert dp.contact_od == pytest.approx(6.625 * 0.0254)


def test_properties_along_md_follow_the_components():
    case = load_case(JINQIAN)
    ds = case.drillstring()
    p = ds.at([10.0, 2600.0, 2834.0, 2843.9])
    assert list(ds.components[i].kind for i in p.component) == ["drill_pipe", "heavy_weight", "stabilizer", "bit"]
    np.testing.assert_allclose(p.contact_od[2], 0.1461)
    assert p.inertia[0] == pytest.approx(np.pi / 64 * (0.1016**4 - (3.34 * 0.0254) ** 4))


def test_jinqian_mesh_about_400_elements_with_the_papers_lengths():
    mesh = build_mesh(load_case(JINQIAN))
    # seed 000: 8.5 m elements in the vertical section, 6 m deflecting/horizontal, ~400 elements
    assert 380 <= mesh.n_elements <= 440
    vertical = mesh.node_md[1:] <= 1400.0 + 1e-9
    np.testing.assert_array_less(mesh.elem_arc_length[vertical], 8.5 + 1e-9)
    assert mesh.elem_arc_length[vertical].max() > 8.0
    lower = (mesh.node_md[:-1] >= 1400.0 - 1e-9) & ~mesh.elem_in_bha
    np.testing.assert_array_less(mesh.elem_arc_length[lower], 6.0 + 1e-9)


def test_every_component_boundary_and_stabilizer_is_a_node():
    case = load_case(JINQIAN)
    mesh = build_mesh(case)
    ds = case.drillstring()
    for b in ds.boundaries:
        assert np.min(np.abs(mesh.node_md - b)) < 1e-6
    assert mesh.stabilizer_nodes.size == 1
    stab = ds.components[2]
    assert mesh.node_md[mesh.stabilizer_nodes[0]] == pytest.approx(0.5 * (stab.md_top + stab.md_bottom))
    assert mesh.node_contact_od[mesh.stabilizer_nodes[0]] == pytest.approx(0.1461)
    # each element lies within one component
    comp_of_nodes = ds.component_at(np.clip(mesh.node_md, ds.top_md, ds.bit_md))
    assert np.all(np.abs(np.diff(comp_of_nodes)) <= 1)


def test_mesh_geometry_chords_and_frames():
    mesh = build_mesh(load_case(JINQIAN))
    chord = np.linalg.norm(np.diff(mesh.node_xyz, axis=0), axis=1)
    np.testing.assert_allclose(chord, mesh.elem_length, rtol=1e-12)
    assert np.all(mesh.elem_length <= mesh.elem_arc_length + 1e-12)
    F = mesh.elem_frames
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", F, F), np.broadcast_to(np.eye(3), F.shape), atol=1e-12)


@pytest.mark.parametrize("path", sorted((ROOT / "examples").glob("*/case.toml")),
                         ids=lambda p: p.parent.name)
def test_every_example_meshes(path):
    mesh = build_mesh(load_case(path))
    assert mesh.n_elements > 10
    assert np.all(mesh.elem_length > 0)
