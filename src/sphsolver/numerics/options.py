"""Numerical options and the registry of schemes: the bottom layer of every default.

No Numba here, so that the command line, the workflow and the config checks
can read the defaults and the allowed values without compiling anything.
Each study says where it departs from these defaults, and why
(``sphsolver.studies.mixer.DEFAULTS``, ``sphsolver.studies.spheric6.SOLVER``).
"""

from dataclasses import dataclass, fields

# Particle-shifting forms, name -> what it is (sphsolver.numerics.shifting; the first
# is the default).  Kept here, without Numba, for the command line and checks.
SHIFTING_FORMS = {
    "paper": "dr = eps R_i every step (eqs. 29-34) [SSF2014], [XSL2009]",
    "fickian": "dr = -A h U dt grad C_i with anti-clumping [LIND2012], [SKILLEN2013], [SUN2017]",
}

# The time-integration schemes, name -> what it is (implementations:
# sphsolver.numerics.schemes.SCHEMES, keyed by the same names; the first is the default).
SCHEMES = {
    "recoupled": "the paper's re-coupled predictor-corrector (eqs. 18-27) [SSF2014], [FM2012]",
    "standard": "standard WCSPH (eqs. 14-17)",
}

# The viscous part of the predictor (eqs. 20-21), name -> what it is.
VISCOUS = {
    "explicit": "V* = V^n + dt (g + nu L V^n); dt <= beta_t dx^2 / nu (eq. 28)",
    "implicit": "(I - theta dt nu L) V* = V^n + dt g + (1 - theta) dt nu L V^n (sphsolver.numerics.viscous; "
                "theta 1 backward Euler, 0.5 Crank-Nicolson); no viscous limit",
    "trbdf2": "TR-BDF2: a trapezoidal stage to t + gamma dt, then BDF2, both solving with "
              "I - (gamma / 2) dt nu L, gamma = 2 - sqrt 2 (sphsolver.numerics.viscous.trbdf2_update): "
              "second order in the viscous sub-step (walls and g held over the step) and "
              "L-stable; no viscous limit",
    "rkc": "V* by s first-order Runge-Kutta-Chebyshev stages (sphsolver.numerics.viscous.rkc_update), "
           "s ~ sqrt(dt nu rho(L) / 2) Laplacian evaluations; no viscous limit",
    "auto": "rkc in the steps where dx^2 / nu would be the smallest limit of eq. 28, "
            "explicit in the others",
}

# Concentration transport, name -> SolverOptions.conservative_diffusion.
TRANSPORTS = {
    "conservative": True,   # pairwise antisymmetric Laplacian [CM1999], no Taylor correction of C
    "paper": False,         # eq. 8 [FM2011] and the Taylor correction of eq. 34, as printed
}

# Conditioning bound of the corrections (SolverOptions.condition_limit = K;
# operators.corrections): B is blended towards
# the identity (the uncorrected gradient) as its condition number kappa(B)
# grows from K to 4 K, and B^ towards the identity (the uncorrected
# Laplacian) as its largest eigenvalue grows from K to 4 K, or fully where B^
# is not positive definite (the Laplacian would be anti-diffusive in one
# direction).  Measured in full runs (6,200-particle mixers, 1,500 steps each;
# SPHERIC test 6 at 9,604 particles to t = 1.3 s): kappa(B) <= 3.4 and the
# eigenvalues of B^ in [0.30, 3.6], so K = 5 leaves every such particle
# untouched, bit for bit; a particle beside a blade tip with 15 neighbours had
# |B^| 100-250 times normal and its density error grew from 4 % to 1,530 % in
# 12 steps (issue 14).  K = inf: no bound.
CONDITION_LIMIT = 5.0


def shifting_form_of(attrs):
    """The shifting form a result file's attributes record (files from before the
    fickian form record none: the paper's)."""
    return str(attrs.get("shifting_form", attrs.get("option_shifting_form", "paper")))


@dataclass
class SolverOptions:
    """Numerical options (the physics lives in the Scene)."""

    scheme: str = "recoupled"          # a key of SCHEMES
    beta_t: float = 0.25               # time-step factor of eq. 28
    shifting: float = 0.05             # eps of eq. 29; 0 switches off either form
    shifting_form: str = "paper"       # a key of SHIFTING_FORMS
    fickian_a: float = 2.0             # A of the fickian form, dr = -A h U dt grad C
    conservative_diffusion: bool = False  # pairwise antisymmetric lap C, no Taylor dC
    max_density_error: float = 0.05    # watchdog threshold on |rho/rho0 - 1|
    reorder_every: int = 50            # steps between cell re-orderings of the fluid
    corrected: bool = True             # False: uncorrected operators (for comparison)
    skin: float = 0.2                  # Verlet skin / h: search only every few steps
    convective_divergence: bool = True  # recoupled: add d_i u_j d_j u_i to eq. 24
    volume_constraint: bool = True     # hold sum m/rho at its initial value (closed domains)
    density_diffusion: float = 0.0     # delta of delta-SPH [MC2009], [AN2010]; 0: off
    bulk_viscosity: float = 0.0        # kinematic bulk viscosity zeta / rho0 (m^2/s), an
    #                                    acoustic damper (schemes._pressure_correction); 0: off
    acoustic_damping: float = 0.0      # damping ratio xi of the box's longest sound waves
    #                                    (sphsolver.numerics.acoustic); 0: off
    acoustic_modes: int = 10           # ... of half-wavelength >= box length / acoustic_modes
    viscous: str = "explicit"          # a key of VISCOUS
    viscous_rtol: float = 1e-10        # implicit: GMRES relative residual
    viscous_theta: float = 1.0         # implicit: 1 backward Euler, 0.5 Crank-Nicolson
    condition_limit: float = CONDITION_LIMIT  # bound on the corrections' conditioning; inf: none
    wall_clearance: float = 0.0        # no-penetration: fluid kept >= this x dx in front of
    #                                    walls (boundaries.wall_clearance); 0: off
    viscous_wall_pressure: bool = False  # wall pressure with mu lap u . n (boundaries); off:
    #                                    dp/dn = rho (g - a) . n, eq. 37 as printed

    def validate(self):
        if self.scheme not in SCHEMES:
            raise ValueError(f"scheme: unknown value {self.scheme!r}; allowed: "
                             f"{', '.join(SCHEMES)}")
        if not self.beta_t > 0.0:
            raise ValueError(f"beta_t: must be > 0, got {self.beta_t}")
        if not self.shifting >= 0.0:
            raise ValueError(f"shifting: must be >= 0, got {self.shifting}")
        if self.shifting_form not in SHIFTING_FORMS:
            raise ValueError(f"shifting_form: unknown value {self.shifting_form!r}; allowed: "
                             f"{', '.join(SHIFTING_FORMS)}")
        if not self.fickian_a > 0.0:
            raise ValueError(f"fickian_a: must be > 0, got {self.fickian_a}")
        if not self.density_diffusion >= 0.0:
            raise ValueError(f"density_diffusion: must be >= 0 (delta of delta-SPH, about "
                             f"0.1; 0 switches it off), got {self.density_diffusion}")
        if not self.bulk_viscosity >= 0.0:
            raise ValueError(f"bulk_viscosity: must be >= 0 (m^2/s, zeta / rho0; 0 switches "
                             f"it off), got {self.bulk_viscosity}")
        if not 0.0 <= self.acoustic_damping <= 2.0:
            raise ValueError(f"acoustic_damping: must be in [0, 2] (the damping ratio of the "
                             f"box's longest sound waves, about 0.5; 0 switches it off), got "
                             f"{self.acoustic_damping}")
        if not (float(self.acoustic_modes).is_integer() and self.acoustic_modes >= 1):
            raise ValueError(f"acoustic_modes: must be a whole number >= 1 (modes along the "
                             f"box's longer side), got {self.acoustic_modes}")
        self.acoustic_modes = int(self.acoustic_modes)
        if self.viscous not in VISCOUS:
            raise ValueError(f"viscous: unknown value {self.viscous!r}; allowed: "
                             f"{', '.join(VISCOUS)}")
        if not 0.5 <= self.viscous_theta <= 1.0:
            raise ValueError(f"viscous_theta: must be in [0.5, 1] (0.5 Crank-Nicolson, "
                             f"1 backward Euler), got {self.viscous_theta}")
        if self.viscous_theta != 1.0 and self.viscous != "implicit":
            raise ValueError(f"viscous_theta: {self.viscous_theta} is used only with "
                             f"viscous implicit, not {self.viscous!r}; allowed: 1 otherwise")
        if not 0.0 < self.viscous_rtol < 1.0:
            raise ValueError(f"viscous_rtol: must be in (0, 1), got {self.viscous_rtol}")
        if not self.condition_limit > 1.0:
            raise ValueError(f"condition_limit: must be > 1 (the condition number of B and "
                             f"the eigenvalues of B^ are about 1 in a full support; inf: no "
                             f"bound), got {self.condition_limit}")
        if not 0.0 <= self.wall_clearance < 0.5:
            raise ValueError(f"wall_clearance: must be in [0, 0.5) (a fraction of dx; the "
                             f"first fluid row sits at dx / 2; 0: off), got {self.wall_clearance}")
        if not isinstance(self.viscous_wall_pressure, bool):
            raise ValueError(f"viscous_wall_pressure: must be true or false, got "
                             f"{self.viscous_wall_pressure!r}")
        if not self.max_density_error > 0.0:
            raise ValueError(f"max_density_error: must be > 0, got {self.max_density_error}")
        return self


_TRUE, _FALSE = ("true", "1", "yes", "on"), ("false", "0", "no", "off")


def check_overrides(pairs, flagged):
    """A command line's ``--option KEY=VALUE`` list: (overrides, error messages).

    flagged maps the SolverOptions fields that have a flag of their own to it
    (e.g. {"scheme": "--scheme"}): setting one through --option is refused,
    since the run would record the flag's value under that name.
    """
    try:
        out = parse_overrides(pairs)
        SolverOptions(**out).validate()
    except ValueError as err:
        return {}, [f"argument --option: {err}"]
    return out, [f"argument --option: {key} has its own flag; use {flagged[key]}"
                 for key in sorted(set(out) & set(flagged))]


def parse_overrides(pairs):
    """SolverOptions overrides from 'key=value' strings: {key: typed value}.

    For options that a study's command line has no flag for (e.g.
    ``corrected=false`` or ``convective_divergence=false``, to measure what a
    term does).  An unknown key or a value that does not convert raises
    ValueError naming the key and what is allowed; the values themselves are
    checked by SolverOptions.validate.
    """
    types = {f.name: type(f.default) for f in fields(SolverOptions)}
    out = {}
    for pair in pairs or ():
        key, sep, text = str(pair).partition("=")
        key, text = key.strip(), text.strip()
        if not sep or key not in types:
            raise ValueError(f"option {pair!r}: expected key=value with key one of "
                             f"{', '.join(types)}")
        kind = types[key]
        if kind is bool:
            if text.lower() not in _TRUE + _FALSE:
                raise ValueError(f"option {key}: {text!r} is not allowed; allowed: "
                                 f"{', '.join(_TRUE + _FALSE)}")
            out[key] = text.lower() in _TRUE
            continue
        try:
            out[key] = kind(text)
        except ValueError:
            what = {int: "an integer", float: "a number"}.get(kind, kind.__name__)
            raise ValueError(f"option {key}: {text!r} is not allowed; allowed: {what}") from None
    return out
