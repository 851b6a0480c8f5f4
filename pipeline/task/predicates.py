"""Declarative success predicates, compiled against a scene and evaluated on sim state.

A predicate is a mapping with exactly one key: a combinator (``all``, ``any``, ``not``) or a
term from ``TERMS``. Names refer to task entities (``box``), child bodies (``button``), their
sites (``table/top``), task joints, or ``robot`` / ``floor``; ``contact`` also takes single
geoms (``shelf/board_1``). Example::

    all:
      - not: {contact: {a: box, b: table}}
      - height: {body: box, above: table/top, min: 0.20}
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from pipeline.errors import ConfigError
from pipeline.task.dag import build_dag
from pipeline.task.schema import TaskConfig


@dataclass
class Height:
    """Body origin height (world z, or above a site) within [min, max]."""

    body: str
    above: str | None = None
    min: float | None = None
    max: float | None = None


@dataclass
class Rise:
    """Body origin height above where it was at reset, within [min, max]."""

    body: str
    min: float | None = None
    max: float | None = None


@dataclass
class Upright:
    """World-z component of the body's z axis above ``min_cos``."""

    body: str
    min_cos: float = 0.8


@dataclass
class Contact:
    """Any contact between geoms of ``a`` and ``b``: each an entity or child body (all geoms
    of its subtree), one geom (``entity/geom``), ``robot`` or ``floor``."""

    a: str
    b: str


@dataclass
class NearHand:
    """At least one palm site within ``max_dist`` of the body origin."""

    body: str
    max_dist: float


@dataclass
class HandsFar:
    """Both palm sites farther than ``min_dist`` from the body origin."""

    body: str
    min_dist: float


@dataclass
class Joint:
    """A task joint's position within [min, max]."""

    name: str
    min: float | None = None
    max: float | None = None


@dataclass
class PlanarDistance:
    """Planar distance between two body origins (or sites) at most ``max``."""

    a: str
    b: str
    max: float


@dataclass
class Static:
    """Body linear speed below ``max_lin`` (m/s) and angular speed below ``max_ang`` (rad/s)."""

    body: str
    max_lin: float = 0.002
    max_ang: float = 0.005


@dataclass
class Grasped:
    """The body touches a hand (the palm adhesion bodies)."""

    body: str


TERMS: dict[str, type] = {
    "height": Height,
    "rise": Rise,
    "upright": Upright,
    "contact": Contact,
    "near_hand": NearHand,
    "hands_far": HandsFar,
    "joint": Joint,
    "planar_distance": PlanarDistance,
    "static": Static,
    "grasped": Grasped,
}
COMBINATORS = ("all", "any", "not")


@dataclass
class Node:
    """A parsed predicate: a combinator over children, or one term."""

    op: str
    children: list[Node] = dataclasses.field(default_factory=list)
    term: object | None = None


def parse(tree, where: str) -> Node:
    """Parse and type-check a predicate tree; errors name ``where`` and the path inside."""
    if OmegaConf.is_config(tree):
        tree = OmegaConf.to_container(tree, resolve=True)
    if not isinstance(tree, dict) or len(tree) != 1:
        raise ConfigError(f"{where}: a predicate is a mapping with exactly one key, got {tree!r}")
    ((op, arg),) = tree.items()
    if op in ("all", "any"):
        if not isinstance(arg, list) or not arg:
            raise ConfigError(f"{where}.{op}: expected a non-empty list of predicates")
        return Node(op, [parse(t, f"{where}.{op}[{i}]") for i, t in enumerate(arg)])
    if op == "not":
        return Node(op, [parse(arg, f"{where}.not")])
    if op not in TERMS:
        raise ConfigError(
            f"{where}: unknown predicate '{op}' (terms: {', '.join(TERMS)}; combinators: {', '.join(COMBINATORS)})"
        )
    if not isinstance(arg, dict):
        raise ConfigError(f"{where}.{op}: expected a mapping of parameters")
    try:
        typed = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(TERMS[op]), arg))
    except OmegaConfBaseException as exc:
        key = exc.full_key or "?"
        reason = "unknown parameter" if "not in" in str(exc) else str(exc).splitlines()[0]
        if type(exc).__name__ == "MissingMandatoryValue":
            reason = "missing parameter"
        raise ConfigError(f"{where}.{op}.{key}: {reason}") from None
    return Node(op, term=typed)


def walk(node: Node):
    yield node
    for child in node.children:
        yield from walk(child)


def _name_kind(term, field_name: str) -> str:
    """What a string parameter names: a joint, a body, a site or body, or a contact party."""
    if field_name == "name":
        return "joint"
    if isinstance(term, Contact):
        return "contact"
    if field_name in ("above", "a", "b"):
        return "site_or_body"
    return "body"


def referenced_names(node: Node) -> dict[str, set[str]]:
    """Names a predicate refers to, by kind: bodies, sites or bodies, contact parties, joints."""
    out: dict[str, set[str]] = {"body": set(), "site_or_body": set(), "contact": set(), "joint": set()}
    for n in walk(node):
        t = n.term
        if t is None:
            continue
        for f in dataclasses.fields(t):
            v = getattr(t, f.name)
            if isinstance(v, str):
                out[_name_kind(t, f.name)].add(v)
    return out


def task_names(task: TaskConfig) -> dict[str, set[str]]:
    ents = [*task.fixtures, *task.objects]
    bodies = {e.name for e in ents} | {b.name for e in ents for b in e.bodies}
    sites = {f"{e.name}/{s.name}" for e in ents for s in e.sites}
    sites |= {f"{b.name}/{s.name}" for e in ents for b in e.bodies for s in b.sites}
    geoms = {f"{e.name}/{g.name}" for e in ents for g in e.geoms}
    geoms |= {f"{b.name}/{g.name}" for e in ents for b in e.bodies for g in b.geoms}
    joints = {b.joint.name for e in ents for b in e.bodies if b.joint is not None}
    return {"body": bodies, "site": sites, "geom": geoms, "joint": joints}


def check_task(task: TaskConfig, where: str) -> Node:
    """Static checks of a task: predicate syntax and names, skills' objects and order."""
    names = task_names(task)
    node = parse(task.success.predicate, f"{where}: success.predicate")
    refs = referenced_names(node)
    special = {"robot", "floor"}
    for kind, pool in (("body", names["body"]), ("joint", names["joint"])):
        for name in refs[kind]:
            if name not in pool:
                raise ConfigError(f"{where}: success.predicate: unknown {kind} '{name}'")
    for name in refs["site_or_body"]:
        if name not in names["body"] | names["site"] | special:
            raise ConfigError(f"{where}: success.predicate: unknown body or site '{name}'")
    for name in refs["contact"]:
        if name not in names["body"] | names["geom"] | special:
            raise ConfigError(f"{where}: success.predicate: unknown entity, body or geom '{name}'")
    skills = {s.name for s in task.skills}
    for i, skill in enumerate(task.skills):
        if skill.object not in names["body"]:
            raise ConfigError(f"{where}: skills[{i}].object: unknown entity '{skill.object}'")
        for dep in [*skill.after, *skill.concurrent_with]:
            if dep not in skills:
                raise ConfigError(f"{where}: skills[{i}] ({skill.name}): unknown skill '{dep}'")
    build_dag(task.skills, where)  # duplicate names, cycles: when the task loads, before any stage runs
    objects = {o.name for o in task.objects}
    for i, ex in enumerate(task.examples):
        for name in ex.objects:
            if name not in objects:
                raise ConfigError(f"{where}: examples[{i}] ({ex.name}): unknown object '{name}'")
        for name in ex.joints:
            if name not in names["joint"]:
                raise ConfigError(f"{where}: examples[{i}] ({ex.name}): unknown task joint '{name}'")
    return node
