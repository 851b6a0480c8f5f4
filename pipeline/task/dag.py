"""The skill precedence DAG: concurrency reduced to precedence (as HumanoidMimicGen does),
then checked for cycles and ordered."""

from __future__ import annotations

from dataclasses import dataclass

from pipeline.errors import HoiforgeError
from pipeline.task.schema import SkillSpec


class SkillGraphError(HoiforgeError):
    """The declared or detected skill structure is inconsistent."""


@dataclass
class SkillDAG:
    nodes: list[str]
    edges: list[tuple[str, str]]  # (before, after)
    groups: list[list[str]]  # concurrent skills, executed together
    order: list[str]  # a topological order

    def predecessors(self, name: str) -> set[str]:
        return {a for a, b in self.edges if b == name}

    def frontier(self, done: set[str]) -> list[str]:
        """Skills whose predecessors are all done (concurrent ones come together)."""
        return [n for n in self.order if n not in done and self.predecessors(n) <= done]


def build_dag(skills: list[SkillSpec], where: str) -> SkillDAG:
    names = [s.name for s in skills]
    if len(set(names)) != len(names):
        raise SkillGraphError(f"{where}: skills: duplicate skill names {names}")
    # Concurrent skills form groups (union-find); a group shares predecessors and successors.
    parent = {n: n for n in names}

    def find(n: str) -> str:
        while parent[n] != n:
            parent[n] = parent[parent[n]]
            n = parent[n]
        return n

    for s in skills:
        for other in s.concurrent_with:
            parent[find(other)] = find(s.name)
    groups: dict[str, list[str]] = {}
    for n in names:
        groups.setdefault(find(n), []).append(n)
    edges = set()
    for s in skills:
        for dep in s.after:
            if dep == s.name:
                raise SkillGraphError(f"{where}: skills: precedence cycle among {dep} (after itself)")
            if find(dep) == find(s.name):
                raise SkillGraphError(f"{where}: skills: '{s.name}' is both after and concurrent with '{dep}'")
            for a in groups[find(dep)]:
                for b in groups[find(s.name)]:
                    edges.add((a, b))
    order = _toposort(names, edges, where)
    return SkillDAG(names, sorted(edges), [g for g in groups.values()], order)


def _toposort(names: list[str], edges: set[tuple[str, str]], where: str) -> list[str]:
    indeg = {n: 0 for n in names}
    for _, b in edges:
        indeg[b] += 1
    ready = [n for n in names if indeg[n] == 0]
    order = []
    while ready:
        n = ready.pop(0)
        order.append(n)
        for a, b in sorted(edges):
            if a == n:
                indeg[b] -= 1
                if indeg[b] == 0:
                    ready.append(b)
    if len(order) != len(names):
        cyclic = sorted(n for n in names if n not in order)
        raise SkillGraphError(f"{where}: skills: precedence cycle among {', '.join(cyclic)}")
    return order
