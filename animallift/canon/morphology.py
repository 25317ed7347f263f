"""Breed morphology → shape-key coefficients, presets, and seeded samplers (fixed and continuous breeds).

The breed table (``breeds.yaml``, loaded by :mod:`animallift.canon.breeds`) gives real-unit figures; this module
maps them onto the template's linear shape space:

* **categorical** figures (ear type, tail carriage, build, coat length) and a per-species base set keys that no
  figure measures (neck carriage, belly line, ear pointiness ...);
* **continuous** figures are matched by solving for nine keys — ``size`` (shoulder height) and body_length,
  limb_length, head_size, muzzle_length, ear_size, tail_length, body_girth, skull_length (a long cranium
  gives a short-faced head its length without inflating it) — so that the shape's
  *measured* morphometrics (:mod:`animallift.canon.measure`) equal the table's: damped Gauss–Newton in log space
  on the scale-free ratios, with a per-species Jacobian (finite differences), keys clipped to a valid range;
* **anatomy** figures (issue 22: chest depth/girth/width, loin, neck, forearm/shank girth, haunch width, hock, paw,
  hump, tail thickness from ``anatomy.yaml``, measured on cross-sections of the mesh) are matched by the keys that
  lay out mass (ANATOMY_KEYS, plus body length/girth, limb and tail length) in a second stage with the head keys
  held; the species base and ``build`` give only their starting values;
* **silhouettes**: a per-species correction fitted to real side-view photos under the figures as a penalty
  (:mod:`animallift.canon.silhouette_bases`) is added to every breed of the species after the figure fit.

Coefficient units: ``animallift.canon.shape_space.KEY_UNITS``; ``size`` scales the whole animal by 1 + β.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import Iterator, Mapping

import numpy as np

from animallift.canon import breed_table
from animallift.canon.breeds import NUMERIC_FIELDS, Breed, Morphology, breeds_of, get_breed, load_breeds
from animallift.canon.measure import ANATOMY_FIGURES
from animallift.canon.shape_space import KEY_UNITS, SHAPE_KEY_NAMES
from animallift.canon.silhouette_bases import correction

SPECIES: tuple[str, ...] = ("dog", "cat", "fox", "wolf", "bear", "lion")
_K = {n: i for i, n in enumerate(SHAPE_KEY_NAMES)}

# keys no table figure measures: head carriage, neck, belly line (sculpted by eye per species). Second pass of
# issue 14: thicker, less tapered legs (the renders' legs read as thin stilts), a domed bear forehead, a broader
# and deeper lion/bear/wolf muzzle (muzzle_width scales the muzzle rings' width and height together); dogs
# unchanged (most of the table's fits are dogs'). Fourth pass (head keys, chosen on fixed renders by the ImageNet
# classifier's p(true species)): a bear's muzzle tapers to its nose behind a stop and its ears are broad; a cat's
# small muzzle tapers below a raised brow. Foxes, wolves and lions did not respond to the head keys (left at 0).
_SPECIES_BASE: dict[str, dict[str, float]] = {
    # Labrador-like: head carried high on a thick neck, broad deep chest, an otter tail
    "dog": {"neck_raise": 0.6, "neck_thickness": 0.3, "chest_width": 0.3, "chest_depth": 0.4, "tail_thickness": 0.4,
            "leg_taper": 0.4, "shoulder_mass": 0.2, "haunch_mass": 0.3},
    # cat: round short skull with a domed forehead and pricked ears, head held up on a short neck, supple tucked
    # waist, strong haunches, short sturdy legs with small round paws
    "cat": {"neck_raise": 0.3, "neck_length": -0.9, "neck_thickness": 0.9, "chest_depth": -0.2, "belly_depth": 0.2,
            "limb_thickness": 1.4, "forehead": 1.6, "leg_taper": 0.2, "waist": 0.5,
            "haunch_mass": 1.2, "shoulder_mass": 0.3, "paw_size": -0.3, "stop": 1.5, "muzzle_taper": 0.5},
    "fox": {"neck_raise": -0.3, "neck_length": -0.6, "chest_depth": -0.3, "limb_thickness": -0.4, "leg_taper": 0.5,
            "waist": 0.4, "paw_size": -0.4, "forehead": 0.2},
    # wolf: head low in line with the back, narrow keel chest, long legs, a ruff, big paws
    "wolf": {"neck_raise": -1.0, "chest_depth": 0.8, "chest_width": -0.8, "belly_depth": -1.0, "neck_thickness": 0.5,
             "leg_taper": 0.4, "shoulder_mass": 0.4, "waist": 0.6, "paw_size": 0.7, "mane": 0.8, "limb_thickness": 0.5},
    # bear: plantigrade feet, big paws, a shoulder hump, columnar legs, a round domed head
    "bear": {"neck_raise": -1.3, "neck_length": -1.2, "neck_thickness": 1.6, "belly_depth": 0.8, "limb_thickness": 0.6,
             "plantigrade": 1.0, "paw_size": 1.6, "shoulder_mass": 1.6, "haunch_mass": 0.8, "leg_taper": -0.2,
             "forehead": 1.0, "stop": 1.5, "muzzle_taper": 1.5, "ear_width": 2.0},
    # lion: big head carried level with the back, heavy forehand, tucked waist
    "lion": {"neck_raise": 0.3, "neck_length": -0.6, "neck_thickness": 0.9, "chest_depth": 0.5, "chest_width": 0.3,
             "belly_depth": -0.3, "limb_thickness": 0.5, "shoulder_mass": 1.0, "haunch_mass": 0.6, "waist": 0.7,
             "leg_taper": 0.2, "paw_size": 1.0, "forehead": 1.3},
}
# muzzle breadth by species on top of the cephalic-index term (a lion's broad blunt muzzle, a cat's small one, a
# fox's narrow one)
_MUZZLE_WIDTH_BASE = {"dog": 0.2, "cat": -1.2, "fox": -0.3, "wolf": 0.2, "bear": 0.5, "lion": 1.4}
# manes and ruffs by table id (males of the maned lions; the mane's fur length comes from the groom)
_MANE = {"lion": 2.2, "white_lion": 2.2, "asiatic_lion": 1.3}
_COAT_MANE = {"long": 0.35, "medium": 0.1}  # long-coated breeds carry a ruff
# ear type → (ear_droop, ear_pointiness); droop unit is 0.8 rad
_EAR = {"erect": (0.0, 0.6), "semi-erect": (0.6, 0.3), "drop": (1.8, -0.2), "rose": (1.1, 0.0), "button": (1.3, 0.2),
        "round": (0.0, -1.0)}
_TAIL = {"bushy": 1.5, "curled": 0.7, "sickle": 0.3, "straight": 0.0, "docked": 0.2, "short": 0.6}  # tail_thickness
_COAT_TAIL = {"hairless": -0.8, "smooth": -0.6, "short": -0.2, "medium": 0.2, "long": 0.5, "wire": 0.0, "curly": 0.2}
# build → (limb_thickness, chest_width, belly_depth)
_BUILD = {"slender": (-0.8, -0.6, -1.4), "lean": (-0.4, -0.3, -0.7), "medium": (0.0, 0.0, 0.0),
          "sturdy": (0.4, 0.4, 0.1), "stocky": (1.0, 1.4, 0.3), "massive": (1.8, 0.8, 0.5)}

# build → muscle mass over shoulders (haunches get 0.7 of it)
_BUILD_MUSCLE = {"slender": -0.4, "lean": -0.2, "medium": 0.0, "sturdy": 0.3, "stocky": 0.6, "massive": 0.9}

# fitted keys and the scale-free figure each one mainly answers to
BREED_KEYS = ("body_length", "limb_length", "head_size", "muzzle_length", "ear_size", "tail_length", "body_girth",
              "skull_length")
RATIOS = ("body_length", "leg_fraction", "head_length", "muzzle_ratio", "ear_size", "tail_length", "mass")
# issue 22: the keys that lay out mass are fitted to the measured anatomy figures (anatomy.yaml) instead of being
# hand-set per species and build; the species base and build only give their starting values
ANATOMY_KEYS = ("chest_depth", "chest_width", "waist", "belly_depth", "neck_thickness", "neck_length",
                "limb_thickness", "leg_taper", "shoulder_mass", "haunch_mass", "paw_size", "tail_thickness",
                "hock", "topline")
FIT_KEYS = BREED_KEYS + ANATOMY_KEYS
FEATURES = RATIOS + ANATOMY_FIGURES
_WEIGHT = np.array([1.0, 1.5, 1.0, 1.0, 0.7, 0.7, 1.2]  # per ratio (log residual)
                   + [1.0] * len(ANATOMY_FIGURES))
_HUMP = ANATOMY_FIGURES.index("hump")
_HUMP_SCALE = 10.0  # the hump (a signed height / h) enters linearly: 0.01 h of hump weighs like 10 % of a ratio
_DAMPING = 1e-3
# skull width (cephalic index): the skull_width key widens the cranium alone and is solved after the main fit so
# the measured breadth / head length matches the table (measure.py's skull_width); broad-headed breeds also get
# a somewhat broader muzzle (muzzle_width β per unit of CI above the species' typical value).
_CI_REF = {"dog": 0.5, "cat": 0.85, "fox": 0.46, "wolf": 0.5, "bear": 0.58, "lion": 0.72}
_MUZZLE_WIDTH_PER_CI = 2.5
_LO_MW, _HI_MW = -1.2, 2.5
_LO_SW, _HI_SW = -1.6, 2.4  # skull_width β range (cage factor 0.6 … 1.6)
# allowed cage factor 1 + unit·β per fitted key (keeps the cage valid and the animal plausible)
_FACTOR = {"body_length": (0.6, 2.2), "limb_length": (0.35, 1.6), "head_size": (0.6, 1.5), "muzzle_length": (0.12, 2.0),
           "ear_size": (0.15, 2.6), "tail_length": (0.05, 2.8), "body_girth": (0.6, 1.9),
           "skull_length": (0.75, 1.9)}
# β range of the anatomy keys (their units differ: factors for radii, 0-based masses and shapes); kept inside the
# range where the cage stays a valid, plausible animal (tests/canon: extremes keep topology and stay watertight)
_BETA = {"chest_depth": (-2.0, 4.0), "chest_width": (-2.0, 4.0), "waist": (-1.0, 2.5), "belly_depth": (-2.5, 3.0),
         "neck_thickness": (-2.0, 4.0), "neck_length": (-2.0, 2.5), "limb_thickness": (-2.0, 5.0),
         "leg_taper": (-0.8, 1.5), "shoulder_mass": (-1.0, 3.0), "haunch_mass": (-1.0, 3.0), "paw_size": (-2.0, 4.0),
         "tail_thickness": (-2.0, 4.0), "plantigrade": (-0.5, 1.2), "hock": (-1.0, 1.5),
         "topline": (-1.5, 2.5)}
_LO = np.array([(_FACTOR[k][0] - 1.0) / KEY_UNITS[k][0] if k in _FACTOR else _BETA[k][0] for k in FIT_KEYS])
_HI = np.array([(_FACTOR[k][1] - 1.0) / KEY_UNITS[k][0] if k in _FACTOR else _BETA[k][1] for k in FIT_KEYS])
_FIT_IDX = np.array([_K[k] for k in FIT_KEYS])


def base_coeffs(species: str, m: Morphology, coat_length: str = "short") -> np.ndarray:
    """Coefficients [K] from the species base and the categorical figures (fitted keys left at 0)."""
    _check_species(species)
    c = np.zeros(len(SHAPE_KEY_NAMES))
    for k, v in _SPECIES_BASE[species].items():
        c[_K[k]] += v
    droop, point = _EAR[m.ear_type]
    c[_K["ear_droop"]] += droop
    c[_K["ear_pointiness"]] += point
    c[_K["tail_thickness"]] += _TAIL[m.tail_carriage] + _COAT_TAIL[coat_length] + (0.3 if species in ("fox", "wolf") else 0.0)
    limb, chest, belly = _BUILD[m.build]
    c[_K["limb_thickness"]] += limb
    c[_K["chest_width"]] += chest
    c[_K["belly_depth"]] += belly
    muscle = _BUILD_MUSCLE[m.build]
    c[_K["shoulder_mass"]] += muscle
    c[_K["haunch_mass"]] += 0.7 * muscle
    c[_K["paw_size"]] += 0.3 * muscle
    return c


def mane_coeff(species: str, breed_id: str | None, coat_length: str) -> float:
    """The ``mane`` key of a breed: maned lions by id, a ruff for long coats (dogs, cats, wolves, foxes)."""
    if breed_id in _MANE:
        return _MANE[breed_id]
    return 0.0 if species in ("lion", "bear") else _COAT_MANE.get(coat_length, 0.0)


# the anatomy group a figure-less fit (a morphology without a table id) takes its figures from
_SPECIES_GROUP = {"dog": "dog", "cat": "cat", "fox": "fox", "wolf": "wolf", "bear": "brown_bear", "lion": "lion"}


def species_anatomy(species: str) -> dict[str, float]:
    """The anatomy figures of a species' base group (anatomy.yaml)."""
    from animallift.canon.anatomy import group_figures
    _check_species(species)
    return dict(group_figures(_SPECIES_GROUP[species]).values)


def breed_anatomy(breed_id: str) -> dict[str, float]:
    """The anatomy figures of a table entry (its group's, inherited)."""
    from animallift.canon.anatomy import figures_of
    return dict(figures_of(get_breed(breed_id).id).values)


def _feature_space(ratios: np.ndarray, anatomy: np.ndarray) -> np.ndarray:
    """Fit features [20]: log ratios, log anatomy figures, the hump linear (× _HUMP_SCALE)."""
    a = np.log(np.maximum(anatomy, 1e-6))
    a[_HUMP] = _HUMP_SCALE * anatomy[_HUMP]
    return np.concatenate([np.log(ratios), a])


def target_features(m: Morphology, anatomy: Mapping[str, float]) -> np.ndarray:
    """The fit's target features [20] (order FEATURES) of a morphology and its anatomy figures."""
    return _feature_space(target_ratios(m), np.array([float(anatomy[k]) for k in ANATOMY_FIGURES]))


def target_ratios(m: Morphology) -> np.ndarray:
    """The scale-free figures [7] (order RATIOS) of a morphology."""
    h = m.shoulder_height_m
    return np.array([m.body_length_m / h, m.leg_fraction, m.head_length_m / h, m.muzzle_ratio, m.ear_size,
                     max(m.tail_length_m, 0.01) / m.body_length_m, m.mass_kg / (1000.0 * h ** 3)])


class _Evaluator:
    """Fast morphometrics of t.shape(c) for the fitter (same arithmetic as template.shape + measure.measure)."""

    def __init__(self, template):
        from animallift.canon.measure import _landmarks
        from animallift.canon.skeleton import JOINT_INDEX

        self.t = template
        self.lm = _landmarks(template)
        self.v0 = template.vertices.astype(np.float64)
        self.dirs = template.shape_dirs.astype(np.float64).reshape(len(template.shape_dirs), -1)
        self.elbow = template.joint_regressor[[JOINT_INDEX["LLeg2"], JOINT_INDEX["RLeg2"]]].astype(np.float64)

    def cephalic_index(self, c: np.ndarray) -> float:
        """Widest head breadth / head length of t.shape(c) (measure.py's skull_width)."""
        v = self.v0 + (np.asarray(c[:-1], dtype=np.float64) @ self.dirs).reshape(self.v0.shape)
        rings = self.lm.rings
        centre = v[rings].mean(axis=1)
        head = np.linalg.norm(v[self.lm.nose].mean(axis=0) - centre[11])
        return float(np.linalg.norm(v[rings[11:, 3]] - v[rings[11:, 9]], axis=1).max() / head)

    def features(self, c: np.ndarray) -> tuple[np.ndarray, float]:
        """(fit features [20] in FEATURES order — see _feature_space —, shoulder height at size 0)."""
        from animallift.canon.measure import measure_anatomy

        r, h, v, nv = self._ratios(c)
        return _feature_space(r, measure_anatomy(self.t, v, nv).array()), h

    def ratios(self, c: np.ndarray) -> tuple[np.ndarray, float]:
        """(ratios [7] in RATIOS order, shoulder height at size 0)."""
        r, h, _, _ = self._ratios(c)
        return r, h

    def _ratios(self, c: np.ndarray) -> tuple[np.ndarray, float, np.ndarray, np.ndarray]:
        """(ratios, h, grounded vertices, the same without the mane bulk) at size 0."""
        from animallift.canon.measure import _polyline, mesh_volume

        v = self.v0 + (np.asarray(c[:-1], dtype=np.float64) @ self.dirs).reshape(self.v0.shape)
        v[:, 2] -= v[self.t.ground_vertices, 2].mean()
        lm = self.lm
        h = v[lm.back, 2].max()
        body = v[lm.chest, 0].max() - v[lm.rump, 0].min()
        elbow = (self.elbow @ v)[:, 2].mean()
        centre = v[lm.rings].mean(axis=1)
        nose = v[lm.nose].mean(axis=0)
        head = np.linalg.norm(nose - centre[11])
        skull = np.linalg.norm(centre[13] - centre[11])
        ear = _polyline(v[lm.ear].mean(axis=1))
        tail = _polyline(v[lm.tail].mean(axis=1))
        nv = v - float(c[_K["mane"]]) * self.dirs[_K["mane"]].reshape(self.v0.shape)  # the body under the mane
        vol = mesh_volume(nv, self.t.faces)
        muzzle = np.linalg.norm(nose - centre[13])
        r = np.array([body / h, elbow / h, head / h, muzzle / skull, ear / head, tail / body, vol / h ** 3])
        return r, float(h), v, nv


@lru_cache(maxsize=2)
def _evaluator(template) -> _Evaluator:
    return _Evaluator(template)


def _template(template=None):
    if template is None:
        from animallift.canon.template import load_template
        template = load_template()
    return template


@lru_cache(maxsize=16)
def _jacobian(template, species: str) -> np.ndarray:
    """d feature / d β at the species base (finite differences), [20 features, 21 fitted keys]."""
    ev = _evaluator(template)
    m = next(b for b in breeds_of(species)).morphology
    c0 = _clip(base_coeffs(species, m))
    return _local_jacobian(ev, c0, ev.features(c0)[0], 0.25)


def _clip(c: np.ndarray) -> np.ndarray:
    c = c.copy()
    c[_FIT_IDX] = np.clip(c[_FIT_IDX], _LO, _HI)
    return c


@dataclass(frozen=True)
class Fit:
    """attributes_to_coeffs result: coeffs [K]; log_error [7] = log(measured / target) per RATIOS entry;
    anatomy_error [13] = log(measured / target) per ANATOMY_FIGURES entry (the hump: measured − target, in h)."""

    coeffs: np.ndarray
    log_error: np.ndarray
    iterations: int
    anatomy_error: np.ndarray = field(default_factory=lambda: np.zeros(len(ANATOMY_FIGURES)))


def fit_coeffs(species: str, m: Morphology, coat_length: str = "short", template=None, iterations: int = 10,
               mane: float | None = None, anatomy: Mapping[str, float] | None = None) -> Fit:
    """Solve the fitted keys so the measured shape matches ``m`` (see the module docstring).

    Damped Gauss–Newton on the weighted log residuals with Broyden updates of the species Jacobian (no extra
    shape evaluations per step) and step halving; keys stay inside their valid range. The skull_width key is
    then solved (secant steps) so the measured cephalic index matches ``m.skull_width``, and the main fit is
    polished once more (the broader skull adds a little mass). ``mane``: the mane key (None: from the coat).
    ``anatomy``: the anatomy figures {ANATOMY_FIGURES name: ratio} (None: the species base group's), fitted
    jointly with the breed figures by the ANATOMY_KEYS."""
    t = _template(template)
    ev = _evaluator(t)
    c = base_coeffs(species, m, coat_length)
    # the species' own ruff (base) plus the breed's mane or coat ruff
    c[_K["mane"]] += mane_coeff(species, None, coat_length) if mane is None else float(mane)
    c[_K["muzzle_width"]] = float(np.clip(_MUZZLE_WIDTH_BASE[species] + _MUZZLE_WIDTH_PER_CI * (m.skull_width - _CI_REF[species]),
                                         _LO_MW, _HI_MW))
    target = target_features(m, species_anatomy(species) if anatomy is None else anatomy)
    c = _clip(c)
    J = _jacobian(t, species)
    c, r, it = _gauss_newton(ev, J.copy(), c, target, iterations, _HEAD_STAGE)
    c, r, it1 = _gauss_newton(ev, J.copy(), c, target, iterations, _BODY_STAGE)
    c = _solve_skull_width(ev, c, m.skull_width)
    c, r, it2 = _gauss_newton(ev, J.copy(), c, target, max(3, iterations // 4), _HEAD_STAGE)
    c, r, it3 = _gauss_newton(ev, J.copy(), c, target, max(3, iterations // 4), _BODY_STAGE)
    it2 += it1 + it3
    # the species' silhouette correction (silhouette_bases.yaml): fitted to real photos under these figures as a
    # penalty, so it is added after their fit, not re-fitted away; the residuals report the corrected body
    dc = correction(species)
    if np.any(dc):
        c = _clip(c + dc)
        r = ev.features(c)[0] - target
    c[_K["size"]] = m.shoulder_height_m / ev.ratios(c)[1] - 1.0
    a = r[len(RATIOS):].copy()
    a[_HUMP] /= _HUMP_SCALE
    # Rounded to 1e-9 (far below any visible change): the solves' last bits depend on what the process computed
    # before (seen: 2.6e-14 on red_fox after three other fits), and the same breed must give the same bytes in
    # every process (the committed table, datagen workers).
    c = np.round(c, 9)
    return Fit(coeffs=c, log_error=r[:len(RATIOS)], iterations=it + it2, anatomy_error=a)


def _solve_skull_width(ev: "_Evaluator", c: np.ndarray, target_ci: float, steps: int = 3) -> np.ndarray:
    """Set the skull_width key so the measured breadth / head length equals ``target_ci`` (secant, clipped)."""
    k = _K["skull_width"]
    c = c.copy()
    x0, f0 = c[k], ev.cephalic_index(c) - target_ci
    x1 = float(np.clip(x0 + (0.5 if f0 < 0 else -0.5), _LO_SW, _HI_SW))
    for _ in range(steps):
        c[k] = x1
        f1 = ev.cephalic_index(c) - target_ci
        if abs(f1) < 2e-3 or abs(f1 - f0) < 1e-9:
            break
        x0, f0, x1 = x1, f1, float(np.clip(x1 - f1 * (x1 - x0) / (f1 - f0), _LO_SW, _HI_SW))
    c[k] = x1
    return c


# The fit runs in two stages so that a figure one stage cannot reach does not pull the other stage's keys: the
# head keys answer to the breed figures alone (as before issue 22: a big head must not make up for a mass the
# trunk lacks), then the trunk, limb and tail keys answer to every figure with the head keys held.
_HEAD_STAGE = (np.array([k in BREED_KEYS for k in FIT_KEYS]),
               np.concatenate([[1.0, 1.5, 1.0, 1.0, 0.7, 0.7, 0.8], np.zeros(len(ANATOMY_FIGURES))]))
# (body length, a sourced figure, outweighs the anatomy estimates; the mass gives way where they disagree)
_BODY_STAGE = (np.array([k in ANATOMY_KEYS or k in ("body_length", "limb_length", "tail_length", "body_girth")
                         for k in FIT_KEYS]),
               np.concatenate([[2.0, 1.5, 1.0, 1.0, 0.7, 1.0, 1.0], np.ones(len(ANATOMY_FIGURES))]))


def _gauss_newton(ev: "_Evaluator", J: np.ndarray, c: np.ndarray, target: np.ndarray, iterations: int,
                  stage: tuple = _BODY_STAGE):
    """(coeffs, residual [20], iterations) of the damped Gauss–Newton fit of the stage's keys from ``c``.

    ``stage`` = (bool mask over FIT_KEYS: the keys this stage moves, weights [20] of the features)."""
    free, weight = stage
    w2 = weight ** 2
    idx = _FIT_IDX[free]
    lo, hi = _LO[free], _HI[free]
    r = ev.features(c)[0] - target
    cost = float(np.sum(w2 * r ** 2))
    it, refreshed = 0, False
    for it in range(1, iterations + 1):
        Js = J[:, free]
        A = Js.T @ (w2[:, None] * Js) + _DAMPING * np.eye(int(free.sum()))
        delta = -np.linalg.solve(A, Js.T @ (w2 * r))
        accepted = False
        for alpha in (1.0, 0.5, 0.25, 0.1):
            beta = np.clip(c[idx] + alpha * delta, lo, hi)
            step = beta - c[idx]
            if not np.any(step):
                break
            c_new = c.copy()
            c_new[idx] = beta
            r_new = ev.features(c_new)[0] - target
            # Broyden: make J reproduce the observed change along the step
            Js = J[:, free]
            J[:, free] = Js + np.outer((r_new - r) - Js @ step, step) / float(step @ step)
            cost_new = float(np.sum(w2 * r_new ** 2))
            if cost_new < cost - 1e-10:
                c, r, cost, accepted = c_new, r_new, cost_new, True
                break
        if np.abs(r).max() < 1e-3:
            break
        if not accepted:
            if refreshed:
                break
            # the Broyden model went stale (strongly non-linear keys, e.g. tiny ears): one fresh
            # finite-difference Jacobian at the current point, then carry on
            J, refreshed = _local_jacobian(ev, c, r + target, free=free, out=J), True
        else:
            refreshed = False
    return c, r, it


def _local_jacobian(ev: "_Evaluator", c: np.ndarray, f0: np.ndarray, h: float = 0.1, free: np.ndarray | None = None,
                    out: np.ndarray | None = None) -> np.ndarray:
    """d feature / d β of the fitted keys at ``c`` (one-sided differences, stepping inwards at the limits);
    ``free``: only these columns (the others of ``out`` are kept)."""
    J = np.empty((len(FEATURES), len(FIT_KEYS))) if out is None else out
    for j, k in enumerate(FIT_KEYS):
        if free is not None and not free[j]:
            continue
        step = -h if c[_K[k]] + h > _HI[j] else h
        cc = c.copy()
        cc[_K[k]] += step
        J[:, j] = (ev.features(cc)[0] - f0) / step
    return J


def attributes_to_coeffs(species: str, morphology: Morphology, coat_length: str = "short", template=None,
                         mane: float | None = None, anatomy: Mapping[str, float] | None = None) -> np.ndarray:
    """Shape-key coefficients float64 [K] (order SHAPE_KEY_NAMES) whose measured morphology matches the figures
    (``anatomy``: the anatomy figures; None = the species base group's)."""
    return fit_coeffs(species, morphology, coat_length, template, mane=mane, anatomy=anatomy).coeffs


def fit_breed(breed_id: str, template=None) -> np.ndarray:
    """Fit a table entry's coefficients [K] now (what the committed table animallift/canon/breed_coeffs.npz holds)."""
    b = get_breed(breed_id)
    return attributes_to_coeffs(b.species, b.morphology, b.coat.length, template,
                                mane=mane_coeff(b.species, b.id, b.coat.length), anatomy=breed_anatomy(b.id))


@lru_cache(maxsize=512)
def breed_coeffs(breed_id: str) -> np.ndarray:
    """Fitted coefficients [K] of a table entry (cached; read-only array): from the committed table when it is
    fresh (canon/breed_table.py), else fitted."""
    c = breed_table.stored(_template()).get(get_breed(breed_id).id)
    c = fit_breed(breed_id) if c is None else c.copy()
    c.setflags(write=False)
    return c


def build_breed_table(template, path=breed_table.TABLE) -> int:
    """Fit every breed-table breed and write the committed table ``path`` (``pipeline precompute``); the count."""
    return breed_table.write(template, {b.id: fit_breed(b.id, template) for b in load_breeds()}, path)


# ------------------------------------------------------------------------------------------- presets (old API)
class _SpeciesBreeds(Mapping):
    """{breed id: sparse coefficient dict} of one species; iteration yields table ids, lookup also accepts the
    old preset names (aliases). Coefficients are fitted lazily."""

    def __init__(self, species: str):
        self._species = species

    def _ids(self) -> tuple[str, ...]:
        return tuple(b.id for b in breeds_of(self._species))

    def __iter__(self) -> Iterator[str]:
        return iter(self._ids())

    def __len__(self) -> int:
        return len(self._ids())

    def __contains__(self, name) -> bool:
        try:
            return get_breed(name, self._species) is not None
        except Exception:
            return False

    def __getitem__(self, name: str) -> dict[str, float]:
        if name not in self:
            raise KeyError(name)
        c = breed_coeffs(get_breed(name, self._species).id)
        return {k: float(c[i]) for i, k in enumerate(SHAPE_KEY_NAMES) if c[i] != 0.0}


BREEDS: dict[str, Mapping[str, dict]] = {s: _SpeciesBreeds(s) for s in SPECIES}
# the species' default breed for preset(species): its most typical ImageNet class
_DEFAULT = {"dog": "labrador_retriever", "cat": "tabby", "fox": "red_fox", "wolf": "timber_wolf", "bear": "brown_bear",
            "lion": "lion"}


@dataclass(frozen=True)
class ShapeSample:
    """A sampled instance: coefficients [K] (order SHAPE_KEY_NAMES), canonical vertices [N,3], joints [35,3].

    ``breed`` is the training label (a table id); ``attributes`` the sampled real-unit figures (continuous
    sampler only) and ``mix`` = {"a", "b", "w"} the two table breeds interpolated with weight w on b."""

    species: str
    breed: str
    coeffs: np.ndarray
    vertices: np.ndarray
    joints: np.ndarray
    attributes: dict = field(default_factory=dict)
    mix: dict = field(default_factory=dict)


def _check_species(species: str) -> None:
    if species not in SPECIES:
        raise ValueError(f"unknown species {species!r}; choose one of {', '.join(SPECIES)}")


def preset(species: str, breed: str | None = None) -> np.ndarray:
    """Coefficient vector [K] of a breed (id or old name; default: the species' typical breed)."""
    _check_species(species)
    name = breed or _DEFAULT[species]
    if name not in BREEDS[species]:
        raise ValueError(f"unknown breed {name!r} for {species}; choose one of {', '.join(BREEDS[species])}")
    return np.array(breed_coeffs(get_breed(name, species).id))


def species_mean(species: str) -> np.ndarray:
    """Mean coefficients [K] over a species' table entries (the per-species baseline)."""
    _check_species(species)
    return np.mean([breed_coeffs(b.id) for b in breeds_of(species)], axis=0)


def interpolate(a: np.ndarray, b: np.ndarray, w: float) -> np.ndarray:
    """(1 − w)·a + w·b: any mix of instances is again a valid instance (linear shape space)."""
    return (1.0 - w) * np.asarray(a, dtype=np.float64) + w * np.asarray(b, dtype=np.float64)


def mix(coeff_list, weights) -> np.ndarray:
    """Convex combination of several coefficient vectors (weights are normalised)."""
    w = np.asarray(weights, dtype=np.float64)
    w = w / w.sum()
    return np.tensordot(w, np.asarray(coeff_list, dtype=np.float64), axes=1)


def sample_coeffs(species: str, rng: np.random.Generator, breed: str | None = None,
                  noise: float = 0.18) -> tuple[str, np.ndarray]:
    """(breed, coefficients): a table breed's coefficients mixed with up to 30 % of a sibling, plus jitter."""
    _check_species(species)
    names = list(BREEDS[species])
    breed = get_breed(breed, species).id if breed else names[int(rng.integers(len(names)))]
    c = preset(species, breed)
    other = names[int(rng.integers(len(names)))]
    c = interpolate(c, preset(species, other), float(rng.uniform(0.0, 0.3)))
    jitter = rng.normal(0.0, noise, size=c.shape)
    jitter[-1] *= 0.3  # size varies less than proportions within a breed
    return breed, c + jitter


def sample(species: str, rng: np.random.Generator, breed: str | None = None, template=None) -> ShapeSample:
    """sample(species, rng) → shape coefficients → canonical vertices + joint positions."""
    template = _template(template)
    breed, c = sample_coeffs(species, rng, breed)
    v, j = template.shape(c)
    return ShapeSample(species=species, breed=breed, coeffs=c.astype(np.float32), vertices=v, joints=j)


# ------------------------------------------------------------------------------------------ continuous breeds
# Perturbation std of each figure, as a log-normal factor exp(N(0, σ)) (≈ σ relative). Lengths are perturbed
# as ratios to the shoulder height and mass as mass / height³, so a taller sample is not also a fatter one.
PERTURB_STD: dict[str, float] = {
    "shoulder_height_m": 0.06,  # within-breed height spread (standards allow about ±5–8 %)
    "body_length_m": 0.04, "leg_fraction": 0.03, "head_length_m": 0.04, "muzzle_ratio": 0.08, "skull_width": 0.04,
    "ear_size": 0.08, "tail_length_m": 0.08, "mass_kg": 0.10,
}
MIX_PROBABILITY = 0.6
"""share of samples interpolated between two breeds (else one breed, perturbed)"""
MAX_MIX = 0.5
"""largest interpolation weight on the second breed (the first stays the nearer one)"""


def _log_figures(m: Morphology) -> np.ndarray:
    """Scale-separated log figures [9]: log height, then log ratios (lengths / height, mass / height³)."""
    h = m.shoulder_height_m
    return np.log([h, m.body_length_m / h, m.leg_fraction, m.head_length_m / h, m.muzzle_ratio, m.skull_width,
                   m.ear_size, max(m.tail_length_m, 0.01) / h, m.mass_kg / h ** 3])


def _from_log(x: np.ndarray, like: Morphology) -> Morphology:
    e = np.exp(x)
    h = e[0]
    return replace(like, shoulder_height_m=h, body_length_m=e[1] * h, leg_fraction=e[2], head_length_m=e[3] * h,
                   muzzle_ratio=e[4], skull_width=e[5], ear_size=e[6], tail_length_m=e[7] * h, mass_kg=e[8] * h ** 3)


_PERTURB = np.array([PERTURB_STD[k] for k in NUMERIC_FIELDS])


def nearest_breed(m: Morphology, candidates: tuple[Breed, ...]) -> Breed:
    """The candidate whose figures are closest to ``m`` (log figures scaled by the perturbation std)."""
    x = _log_figures(m)
    d = [np.sum(((x - _log_figures(b.morphology)) / _PERTURB) ** 2) for b in candidates]
    return candidates[int(np.argmin(d))]


@dataclass(frozen=True)
class BreedSample:
    """A continuous breed: ``breed`` = nearest table id (the label), ``attributes`` the sampled figures,
    ``coeffs`` float64 [K], ``a``/``b``/``w`` the interpolated entries (b = a, w = 0 when not mixed)."""

    species: str
    breed: str
    attributes: Morphology
    coeffs: np.ndarray
    a: str
    b: str
    w: float

    @property
    def entry(self) -> Breed:
        return get_breed(self.breed)


def sample_breed(rng: np.random.Generator, species: str | None = None, split: str | None = None,
                 splits: Mapping[str, str] | None = None, breed: str | None = None, template=None) -> BreedSample:
    """Sample a breed that need not exist: pick entry a (uniform species, then uniform breed, or the given
    ``species``/``breed``), mix with a second entry b of the same species and split with probability
    MIX_PROBABILITY (log-linear interpolation of the figures, weight w ~ U(0, MAX_MIX); categorical figures
    and the coat follow a), perturb every figure by PERTURB_STD, fit the coefficients, and label the result
    with the nearest entry among a's species and split.

    ``split`` restricts the entries to those with ``splits[id] == split`` (``splits``: breed id → split, e.g.
    datagen's breed-level split); without ``splits`` every entry is one pool. Draws a fixed number of values.
    """
    pool = [b for b in load_breeds() if splits is None or split is None or splits.get(b.id) == split]
    if species is not None:
        _check_species(species)
    if breed is not None:
        a = get_breed(breed, species)
    else:
        names = sorted({b.species for b in pool}) if species is None else [species]
        if not names:
            raise ValueError(f"no table breeds in split {split!r}")
        sp = names[int(rng.integers(len(names)))]
        cands = [b for b in pool if b.species == sp]
        if not cands:
            raise ValueError(f"no {sp} breeds in split {split!r}")
        a = cands[int(rng.integers(len(cands)))]
    group = splits.get(a.id) if splits is not None else None
    siblings = tuple(b for b in load_breeds() if b.species == a.species and (splits is None or splits.get(b.id) == group))
    other = siblings[int(rng.integers(len(siblings)))]
    mixed = rng.random() < MIX_PROBABILITY
    w = float(rng.uniform(0.0, MAX_MIX)) if mixed else 0.0
    noise = rng.standard_normal(len(NUMERIC_FIELDS))
    if not mixed:
        other = a
    x = (1.0 - w) * _log_figures(a.morphology) + w * _log_figures(other.morphology) + _PERTURB * noise
    attrs = _from_log(x, a.morphology)
    mane = (1.0 - w) * mane_coeff(a.species, a.id, a.coat.length) + w * mane_coeff(other.species, other.id,
                                                                                   other.coat.length)
    # anatomy figures: log-linear mix of the two entries' (the hump, signed, linearly)
    fa, fb = breed_anatomy(a.id), breed_anatomy(other.id)
    anatomy = {k: (1.0 - w) * fa[k] + w * fb[k] if k == "hump" else float(np.exp((1.0 - w) * np.log(fa[k]) + w * np.log(fb[k])))
               for k in ANATOMY_FIGURES}
    coeffs = attributes_to_coeffs(a.species, attrs, a.coat.length, template, mane=mane, anatomy=anatomy)
    label = nearest_breed(attrs, siblings)
    return BreedSample(species=a.species, breed=label.id, attributes=attrs, coeffs=coeffs, a=a.id, b=other.id, w=w)


def sample_continuous(species: str, rng: np.random.Generator, breed: str | None = None,
                      splits: Mapping[str, str] | None = None, template=None) -> ShapeSample:
    """A continuous-breed ShapeSample of ``breed`` (entry a; partners from its split): datagen's shape sampler."""
    t = _template(template)
    s = sample_breed(rng, species=species, breed=breed, splits=splits, template=t)
    v, j = t.shape(s.coeffs)
    return ShapeSample(species=s.species, breed=s.breed, coeffs=s.coeffs.astype(np.float32), vertices=v, joints=j,
                       attributes={k: round(float(getattr(s.attributes, k)), 5) for k in NUMERIC_FIELDS},
                       mix={"a": s.a, "b": s.b, "w": round(s.w, 6)})
