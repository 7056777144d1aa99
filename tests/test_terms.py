"""The density update as a list of terms (sphsolver.numerics.schemes), the step context and the citations.

* each scheme's term list is the one its docstring names, and the dict of
  updates covers every scheme;
* each term vanishes where it should (uniform and rigid-rotation velocity
  fields, linear pressure) and gives the exact value of a rigid rotation
  (d_i u_j d_j u_i = -2 omega^2, lap p / rho = +2 omega^2: their sum, the
  re-coupling part P of eq. 24, vanishes);
* the combination is evaluated in the order the schemes always used
  (bit-for-bit, not to a tolerance), and the convective flag drops its term;
* the step context lists every field the schemes and the step read;
* every citation key of src/sphsolver is defined in docs/references.md.
"""

import dataclasses
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
from test_operators import lattice  # the same particle sets
import pytest

from sphsolver.numerics import neighbours
from sphsolver.numerics import operators as op
from sphsolver.numerics import schemes
from sphsolver.numerics.simulation import _Context

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "sphsolver"
REFERENCES = ROOT / "docs" / "references.md"
OMEGA = 1.7
RHO0 = 1000.0


# ------------------------------------------------------------------ fixtures
def _lattice(nx=30, jitter=0.0, seed=0):
    return lattice(nx, jitter, seed)


def _context(x, y, dx, convective=True):
    """A real step context for fluid particles only (no boundary particles)."""
    n = x.size
    h = 2.5 * dx
    nl = neighbours.build(x, y, h, (0.0, 0.0), (1.0, 1.0))
    V = np.full(n, dx * dx)
    B, Bh, E, R = op.corrections(n, nl.start, nl.j, nl.rx, nl.ry, nl.r, nl.w, nl.gx, nl.gy, V)
    empty = np.zeros(0)
    ctx = _Context(nf=n, nl=nl, V=V, B=B, Bh=Bh, E=E, R=R, bu=empty, bv=empty, bomega=empty,
                   bgax=empty, bgay=empty, bnx=empty, bny=empty, bdepth=empty,
                   g=np.zeros(2), nu=1e-3, c0=10.0, rho0=RHO0, p0=0.0, convective=convective)
    d = np.minimum(np.minimum(x, 1.0 - x), np.minimum(y, 1.0 - y))
    return ctx, d >= h


def _inputs(ctx, u, v, p, dt=1e-3):
    """DensityInputs as step_recoupled builds them, with V* = (u, v)."""
    n = ctx.nf
    rho = np.full(n, RHO0)
    s = SimpleNamespace(u=u, v=v, p=p, rho=rho, m=ctx.V * RHO0)
    grads, laps, _ = op.gradient_laplacian(n, ctx.nl.start, ctx.nl.j, ctx.nl.rx, ctx.nl.ry,
                                           ctx.nl.r, ctx.nl.gx, ctx.nl.gy, ctx.V, ctx.B,
                                           ctx.Bh, ctx.E, np.stack((u, v, p)), s.m, rho,
                                           np.empty((0, n)))
    return schemes.DensityInputs(ctx, s, dt, rho, grads[0], grads[1], lap_p=laps[2],
                                 u_star=u, v_star=v)


@pytest.fixture(scope="module")
def rotation():
    """Rigid rotation about the square's centre on a jittered lattice, p = rho0 omega^2 r^2 / 2."""
    x, y, dx = _lattice(jitter=0.25, seed=3)
    ctx, interior = _context(x, y, dx)
    xc, yc = x - 0.5, y - 0.5
    q = _inputs(ctx, -OMEGA * yc, OMEGA * xc, 0.5 * RHO0 * OMEGA ** 2 * (xc ** 2 + yc ** 2))
    return q, interior


# ------------------------------------------------------------- term lists
def _documented_terms(fn):
    m = re.search(r"Density terms: ([a-z_]+(?:, [a-z_]+)*)", fn.__doc__)
    assert m, f"{fn.__name__}: docstring names no 'Density terms: ...'"
    return tuple(m.group(1).split(", "))


def test_every_scheme_has_a_density_update():
    assert schemes.DENSITY_UPDATES.keys() == schemes.SCHEMES.keys()


@pytest.mark.parametrize("name", sorted(schemes.SCHEMES))
def test_term_list_is_the_documented_one(name):
    update = schemes.DENSITY_UPDATES[name]
    assert update.names == _documented_terms(schemes.SCHEMES[name])
    assert len(set(update.names)) == len(update.names)


def test_term_lists_and_combinations():
    assert schemes.STANDARD_DENSITY.names == ("divergence", "density_diffusion")
    assert schemes.STANDARD_DENSITY.combine is schemes.explicit_update
    assert schemes.RECOUPLED_DENSITY.names == ("divergence", "density_diffusion",
                                               "pressure_laplacian", "convective")
    assert schemes.RECOUPLED_DENSITY.combine is schemes.recoupled_update
    parts = {t.name: t.part for t in schemes.RECOUPLED_DENSITY.terms}
    assert parts == {"divergence": schemes.RATE, "density_diffusion": schemes.RATE,
                     "pressure_laplacian": schemes.COUPLING, "convective": schemes.COUPLING}


@pytest.mark.parametrize("update", [schemes.STANDARD_DENSITY, schemes.RECOUPLED_DENSITY])
def test_every_term_is_documented_with_a_source(update):
    for term in update.terms:
        doc = term.evaluate.__doc__ or ""
        assert re.search(r"\[[A-Z]+[0-9]{4}[a-z]?[],]", doc) or "this project's addition" in doc, \
            f"{term.name}: no citation key in the docstring of {term.evaluate.__name__}"
        assert not term.flag or term.flag in {f.name for f in dataclasses.fields(_Context)}


# --------------------------------------------------------- where terms vanish
def test_divergence_of_a_uniform_field_is_zero():
    x, y, dx = _lattice()
    ctx, _ = _context(x, y, dx)
    n = x.size
    q = _inputs(ctx, np.full(n, 0.3), np.full(n, -1.1), np.zeros(n))
    # V* given: the divergence pass (re-coupled); without: the gradient trace (standard)
    assert np.max(np.abs(schemes.velocity_divergence(q))) < 1e-12
    q0 = dataclasses.replace(q, u_star=None, v_star=None)
    assert np.max(np.abs(schemes.velocity_divergence(q0))) < 1e-12
    assert np.max(np.abs(schemes.convective_correction(q))) < 1e-20


def test_divergence_of_a_rotation_is_zero(rotation):
    q, _ = rotation
    assert np.max(np.abs(schemes.velocity_divergence(q))) < 1e-10 * OMEGA
    q0 = dataclasses.replace(q, u_star=None, v_star=None)
    assert np.max(np.abs(schemes.velocity_divergence(q0))) < 1e-10 * OMEGA


def test_convective_term_of_a_rotation(rotation):
    """d_i u_j d_j u_i = 2 d_y u d_x v = -2 omega^2 (the corrected gradient is exact)."""
    q, _ = rotation
    np.testing.assert_allclose(schemes.convective_correction(q), -2.0 * OMEGA ** 2, rtol=1e-9)


def test_pressure_laplacian_of_a_rotation(rotation):
    """lap p / rho = 2 omega^2 for p = rho omega^2 r^2 / 2 (eq. 8 is exact for quadratics)."""
    q, interior = rotation
    np.testing.assert_allclose(schemes.pressure_laplacian(q)[interior], 2.0 * OMEGA ** 2,
                               rtol=1e-8)


def test_recoupling_part_vanishes_in_rigid_rotation(rotation):
    """lap p / rho + d_i u_j d_j u_i = 0: a steadily rotating fluid keeps its density."""
    q, interior = rotation
    P = schemes.RECOUPLED_DENSITY.part_sum(q, schemes.COUPLING)
    assert np.max(np.abs(P[interior])) < 1e-8 * OMEGA ** 2
    rho_new = schemes.RECOUPLED_DENSITY(q)
    assert np.max(np.abs(rho_new[interior] / RHO0 - 1.0)) < 1e-12


def test_pressure_laplacian_of_a_linear_pressure_is_zero():
    x, y, dx = _lattice(jitter=0.25, seed=1)
    ctx, _ = _context(x, y, dx)
    n = x.size
    q = _inputs(ctx, np.zeros(n), np.zeros(n), 2.0e3 + RHO0 * 9.81 * (1.0 - y))
    assert np.max(np.abs(schemes.pressure_laplacian(q))) < 1e-8


# ------------------------------------------------- combination, bit for bit
def _random_inputs(convective=True, seed=7, n=257):
    rng = np.random.default_rng(seed)
    ctx = SimpleNamespace(convective=convective, density_diffusion=0.0)   # delta-SPH off
    gu = rng.normal(size=(n, 2))
    gv = rng.normal(size=(n, 2))
    q = schemes.DensityInputs(ctx, None, 3.7e-4, RHO0 * (1.0 + 0.01 * rng.normal(size=n)),
                              gu, gv, lap_p=1e4 * rng.normal(size=n))
    div_star = rng.normal(size=n)
    return q, div_star


def _with_divergence(update, div_star):
    """The same update with the V* divergence pass replaced by given values."""
    fixed = schemes.DensityTerm("divergence", schemes.RATE, lambda q: div_star)
    return dataclasses.replace(update, terms=(fixed,) + update.terms[1:])


@pytest.mark.parametrize("convective", [True, False])
def test_recoupled_update_is_eq_24_operation_for_operation(convective):
    q, div_star = _random_inputs(convective)
    got = _with_divergence(schemes.RECOUPLED_DENSITY, div_star)(q)
    rho_n, dt, gu, gv = q.rho_n, q.dt, q.grad_u, q.grad_v
    # the expression of step_recoupled before the terms had their own functions
    pdiv = q.lap_p / rho_n
    if convective:
        pdiv = pdiv + (gu[:, 0] ** 2 + 2.0 * gu[:, 1] * gv[:, 0] + gv[:, 1] ** 2)
    assert np.array_equal(got, rho_n / (1.0 + dt * (div_star - dt * pdiv)))


def test_standard_update_is_eq_14_operation_for_operation():
    q, _ = _random_inputs()
    div = q.grad_u[:, 0] + q.grad_v[:, 1]
    assert np.array_equal(schemes.STANDARD_DENSITY(q), q.rho_n * (1.0 - q.dt * div))


def test_a_new_term_is_one_entry():
    """A RATE term added to the standard scheme enters R after the divergence."""
    q, _ = _random_inputs()
    extra = np.linspace(-1.0, 1.0, q.rho_n.size)
    term = schemes.DensityTerm("test_term", schemes.RATE, lambda q: extra)
    update = schemes.DensityUpdate(schemes.STANDARD_DENSITY.terms + (term,),
                                   schemes.explicit_update)
    div = q.grad_u[:, 0] + q.grad_v[:, 1]
    assert update.names == ("divergence", "density_diffusion", "test_term")
    assert np.array_equal(update(q), q.rho_n * (1.0 - q.dt * (div + extra)))


def test_explicit_update_has_no_coupling_part():
    q, _ = _random_inputs()
    update = schemes.DensityUpdate(schemes.STANDARD_DENSITY.terms + (schemes.PRESSURE_LAPLACIAN,),
                                   schemes.explicit_update)
    with pytest.raises(ValueError, match="no re-coupling part"):
        update(q)


# ------------------------------------------------------------ step context
def test_context_lists_every_field_the_step_reads():
    fields = {f.name for f in dataclasses.fields(_Context)}
    used = set()
    for name in ("numerics/schemes.py", "numerics/simulation.py", "numerics/forces.py", "numerics/viscous.py"):
        used |= set(re.findall(r"\bctx\.([A-Za-z_]\w*)", (SRC / name).read_text()))
    assert used <= fields, f"fields read but not declared: {sorted(used - fields)}"
    assert dataclasses.is_dataclass(_Context) and _Context.__doc__


def test_context_is_read_only():
    x, y, dx = _lattice(nx=10)
    ctx, _ = _context(x, y, dx)
    with pytest.raises(dataclasses.FrozenInstanceError):
        ctx.nu = 1.0


# --------------------------------------------------------------- citations
KEY = re.compile(r"\[([A-Z]+[0-9]{4}[a-z]?)(?:, eqs?\. [0-9]+(?:-[0-9]+)?)?\]")


def _defined_keys():
    text = REFERENCES.read_text()
    return dict(re.findall(r"^- \*\*\[([A-Z]+[0-9]{4}[a-z]?)\]\*\*(.*?)(?=^- \*\*|\Z)", text,
                           re.M | re.S))


def test_every_citation_key_is_defined():
    defined = _defined_keys()
    used = {}
    for path in sorted(SRC.rglob("*.py")):
        for key in KEY.findall(path.read_text()):
            used.setdefault(key, path.name)
    assert used, "no citation keys found"
    missing = {k: f for k, f in used.items() if k not in defined}
    assert not missing, f"keys used but not defined in docs/references.md: {missing}"


def test_every_reference_has_a_doi_or_says_it_has_none():
    for key, entry in _defined_keys().items():
        assert "doi.org/10." in entry or "No DOI known" in entry, key
        if "doi.org/10." in entry:
            assert "DOI checked" in entry or "DOI not checked" in entry, key
