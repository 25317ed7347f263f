"""The breed knowledge table (``breeds.yaml``): typed, validated at load, one entry per ImageNet breed class.

``load_breeds()`` returns every entry as a frozen :class:`Breed` (file order: dogs by ImageNet index, then the
wild species and cats); ``imagenet_to_breed()`` maps ImageNet-1k class index → breed id; ``get_breed(name)``
accepts ids and the old preset names (aliases). Units and field meanings are documented at the top of the YAML.
Shape-key coefficients of an entry come from :func:`animallift.canon.morphology.attributes_to_coeffs`.
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from functools import lru_cache
from pathlib import Path
from typing import Mapping

from animallift.errors import AnimalLiftError

TABLE_PATH = Path(__file__).with_name("breeds.yaml")
TABLE_VERSION = 1
SPECIES: tuple[str, ...] = ("dog", "cat", "fox", "wolf", "bear", "lion")  # = morphology.SPECIES
EAR_TYPES = ("erect", "semi-erect", "drop", "rose", "button", "round")
TAIL_CARRIAGES = ("curled", "sickle", "straight", "bushy", "docked", "short")
BUILDS = ("slender", "lean", "medium", "sturdy", "stocky", "massive")
COAT_LENGTHS = ("hairless", "smooth", "short", "medium", "long", "wire", "curly")
PATTERNS = ("solid", "bicolour", "tricolour", "tan_points", "saddle", "sable", "mask", "brindle", "merle", "piebald",
            "ticked", "spotted", "tuxedo", "grizzle", "tabby", "points", "agouti")
SOURCE_GROUPS = ("height", "mass", "proportions", "form", "coat")


class BreedTableError(AnimalLiftError):
    """breeds.yaml (or an override of it) is malformed: unknown key, value out of range, duplicate id."""


@dataclass(frozen=True)
class Morphology:
    """Real-unit morphology of a typical adult (definitions: breeds.yaml header and canon/measure.py)."""

    shoulder_height_m: float
    body_length_m: float
    leg_fraction: float
    head_length_m: float
    muzzle_ratio: float
    skull_width: float
    ear_type: str
    ear_size: float
    tail_length_m: float
    tail_carriage: str
    build: str
    mass_kg: float

    def numeric(self) -> dict[str, float]:
        """The continuous figures {name: value} (the ones the sampler interpolates and perturbs)."""
        return {k: getattr(self, k) for k in NUMERIC_FIELDS}


NUMERIC_FIELDS = ("shoulder_height_m", "body_length_m", "leg_fraction", "head_length_m", "muzzle_ratio",
                  "skull_width", "ear_size", "tail_length_m", "mass_kg")
# accepted range per numeric figure (inclusive): guards against unit slips (cm for m, lb for kg)
RANGES: dict[str, tuple[float, float]] = {
    "shoulder_height_m": (0.12, 1.6), "body_length_m": (0.12, 2.6), "leg_fraction": (0.2, 0.7),
    "head_length_m": (0.05, 0.7), "muzzle_ratio": (0.05, 1.6), "skull_width": (0.3, 1.1), "ear_size": (0.05, 1.2),
    "tail_length_m": (0.0, 1.2), "mass_kg": (0.8, 800.0),
}


@dataclass(frozen=True)
class Colour:
    name: str
    srgb: tuple[float, float, float]
    """sRGB in [0,1]"""


@dataclass(frozen=True)
class Coat:
    length: str
    """hairless | smooth | short | medium | long | wire | curly"""
    pattern: str
    colours: tuple[Colour, ...]
    """typical colours, most common first"""


@dataclass(frozen=True)
class Sources:
    """The document behind each figure group ("estimate" where none was read)."""

    height: str
    mass: str
    proportions: str
    form: str
    coat: str


@dataclass(frozen=True)
class Breed:
    """One table entry. ``id`` is the slug used as the training label; ``imagenet`` the ImageNet-1k class
    indices it covers (empty for non-ImageNet breeds); ``aliases`` older preset names that resolve to it."""

    id: str
    name: str
    wordnet: str | None
    synset: str | None
    imagenet: tuple[int, ...]
    species: str
    aliases: tuple[str, ...]
    morphology: Morphology
    coat: Coat
    source: Sources
    # Its fitted shape-key coefficients: canon.morphology.breed_coeffs(id) (a method here would import back into
    # morphology, which imports this module).


def _check_keys(d: Mapping, cls, where: str, optional=()) -> None:
    if not isinstance(d, Mapping):
        raise BreedTableError(f"{where}: expected a mapping, got {type(d).__name__}")
    names = {f.name for f in fields(cls)}
    unknown = sorted(set(d) - names)
    if unknown:
        raise BreedTableError(f"{where}: unknown key {unknown[0]!r}; allowed: {', '.join(sorted(names))}")
    missing = sorted(names - set(d) - set(optional))
    if missing:
        raise BreedTableError(f"{where}: missing key {missing[0]!r}")


def _choice(value, allowed, where: str) -> str:
    if value not in allowed:
        raise BreedTableError(f"{where}: {value!r} is not one of {', '.join(allowed)}")
    return value


def _morphology(d: Mapping, where: str) -> Morphology:
    _check_keys(d, Morphology, where)
    out = {}
    for k in NUMERIC_FIELDS:
        v = d[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise BreedTableError(f"{where}.{k}: expected a number, got {v!r}")
        lo, hi = RANGES[k]
        if not lo <= float(v) <= hi:
            raise BreedTableError(f"{where}.{k} = {v} is outside [{lo}, {hi}] (check the unit)")
        out[k] = float(v)
    out["ear_type"] = _choice(d["ear_type"], EAR_TYPES, f"{where}.ear_type")
    out["tail_carriage"] = _choice(d["tail_carriage"], TAIL_CARRIAGES, f"{where}.tail_carriage")
    out["build"] = _choice(d["build"], BUILDS, f"{where}.build")
    return Morphology(**out)


def _coat(d: Mapping, where: str) -> Coat:
    _check_keys(d, Coat, where)
    cols = d["colours"]
    if not isinstance(cols, list) or not cols:
        raise BreedTableError(f"{where}.colours: expected a non-empty list")
    parsed = []
    for i, c in enumerate(cols):
        _check_keys(c, Colour, f"{where}.colours[{i}]")
        rgb = c["srgb"]
        if not (isinstance(rgb, list) and len(rgb) == 3 and all(isinstance(x, (int, float)) and 0 <= x <= 1 for x in rgb)):
            raise BreedTableError(f"{where}.colours[{i}].srgb: expected three numbers in [0,1], got {rgb!r}")
        parsed.append(Colour(str(c["name"]), tuple(float(x) for x in rgb)))
    return Coat(length=_choice(d["length"], COAT_LENGTHS, f"{where}.length"),
                pattern=_choice(d["pattern"], PATTERNS, f"{where}.pattern"), colours=tuple(parsed))


def _sources(d: Mapping, where: str) -> Sources:
    _check_keys(d, Sources, where)
    for k in SOURCE_GROUPS:
        if not isinstance(d[k], str) or not d[k].strip():
            raise BreedTableError(f"{where}.{k}: every figure group needs a source (a document name or 'estimate')")
    return Sources(**{k: d[k].strip() for k in SOURCE_GROUPS})


def parse_table(doc: Mapping, origin: str = "breeds.yaml") -> tuple[Breed, ...]:
    """Validate a parsed table document; returns its entries. Raises BreedTableError naming the entry and key."""
    if not isinstance(doc, Mapping) or set(doc) != {"version", "breeds"}:
        raise BreedTableError(f"{origin}: expected exactly the top-level keys 'version' and 'breeds'")
    if doc["version"] != TABLE_VERSION:
        raise BreedTableError(f"{origin}: version {doc['version']!r} is not supported (expected {TABLE_VERSION})")
    out: list[Breed] = []
    names: dict[str, str] = {}
    classes: dict[int, str] = {}
    for i, e in enumerate(doc["breeds"]):
        where = f"{origin}: breeds[{i}]" + (f" ({e.get('id')})" if isinstance(e, Mapping) else "")
        _check_keys(e, Breed, where, optional=("aliases",))
        bid = e["id"]
        if not isinstance(bid, str) or not bid.replace("_", "").isalnum() or bid != bid.lower():
            raise BreedTableError(f"{where}: id must be a lower-case slug (a-z, 0-9, _), got {bid!r}")
        species = _choice(e["species"], SPECIES, f"{where}.species")
        inet = e["imagenet"]
        inet = () if inet is None else tuple(inet)
        for c in inet:
            if not isinstance(c, int) or not 0 <= c < 1000:
                raise BreedTableError(f"{where}.imagenet: {c!r} is not an ImageNet-1k class index")
            if c in classes:
                raise BreedTableError(f"{where}.imagenet: class {c} already belongs to {classes[c]!r}")
            classes[c] = bid
        aliases = tuple(e.get("aliases") or ())
        for n in (bid, *aliases):
            if n in names:
                raise BreedTableError(f"{where}: name {n!r} is already used by {names[n]!r}")
            names[n] = bid
        out.append(Breed(id=bid, name=str(e["name"]), wordnet=e["wordnet"], synset=e["synset"], imagenet=inet,
                         species=species, aliases=aliases, morphology=_morphology(e["morphology"], f"{where}.morphology"),
                         coat=_coat(e["coat"], f"{where}.coat"), source=_sources(e["source"], f"{where}.source")))
    return tuple(out)


@lru_cache(maxsize=2)
def _load(path: str) -> tuple[Breed, ...]:
    import yaml

    try:
        doc = yaml.load(Path(path).read_text(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except (OSError, yaml.YAMLError) as exc:
        raise BreedTableError(f"cannot read the breed table {path}: {exc}") from exc
    return parse_table(doc, Path(path).name)


def load_breeds() -> tuple[Breed, ...]:
    """Every entry of the shipped table, in file order (cached)."""
    return _load(str(TABLE_PATH))


@lru_cache(maxsize=1)
def _by_name() -> dict[str, Breed]:
    out = {}
    for b in load_breeds():
        out[b.id] = b
        for a in b.aliases:
            out[a] = b
    return out


def get_breed(name: str, species: str | None = None) -> Breed:
    """The entry with this id or alias; ``species`` (optional) must match. Raises BreedTableError."""
    b = _by_name().get(name)
    if b is None or (species is not None and b.species != species):
        choices = ", ".join(x.id for x in breeds_of(species)) if species in SPECIES else "see breeds.yaml"
        raise BreedTableError(f"unknown breed {name!r}" + (f" for {species}" if species else "") + f"; choose one of {choices}")
    return b


def breeds_of(species: str) -> tuple[Breed, ...]:
    """The entries of one species, in file order."""
    return tuple(b for b in load_breeds() if b.species == species)


@lru_cache(maxsize=1)
def imagenet_to_breed() -> dict[int, str]:
    """ImageNet-1k class index → breed id, for every class the table covers."""
    return {c: b.id for b in load_breeds() for c in b.imagenet}


def aliases() -> dict[str, str]:
    """Old preset name → breed id."""
    return {a: b.id for b in load_breeds() for a in b.aliases}
