"""What English says names are like: synonyms, hypernyms and hyponyms of the names of things.

The tables of the prior know a few hundred object names; people and scenes use many more ("teddy
bear", "novel", "yogurt"). The lexicon relates a name the tables lack to names they have, so that the
prior can rank with the evidence of the known things a name is most like, and the target resolver can
take a synonym for a class of the robot's perception.

The data is Princeton WordNet 3.0's noun hierarchy under ``physical_entity.n.01`` (things and places),
derived once by scripts/derive_lexicon.py and shipped as godhs_bt/reasoning/data/lexicon.json.gz with
WordNet's licence beside it: nothing is downloaded at run time.

Similarity is Lin's (1998), ``2 IC(lcs) / (IC(a) + IC(b))``, with the intrinsic information content
of Seco, Veale and Hayes (2004), ``IC(c) = 1 - log(1 + hyponyms(c)) / log(senses)``: ``lcs`` is the
common hypernym of two senses with the most information. A general hypernym says little (a stapler
and a coffee machine are both machines, and "machine" has hundreds of kinds), a specific one much
(a lime and a lemon are both citrus fruit); depth alone, as Wu and Palmer's measure has it, rates
both alike. Two names are as similar as their most similar senses; later senses count a little less
(WordNet lists a word's senses by frequency, so "orange" the fruit before the colour, and "case" the
container before the pillowcase). A name WordNet lacks is read by its head, the last words it has
(``flat_screwdriver`` -> ``screwdriver``), as an unnamed kind of it: its information content is
halfway between its head's and a leaf's.
"""

from __future__ import annotations

import gzip
import json
import math
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache, cached_property, lru_cache
from importlib import resources
from typing import Any, Literal

# How much a later sense of the asked-about name counts: sense k (from 0) is worth 1 - k * this.
SENSE_DISCOUNT = 0.03

Relation = Literal["synonym", "hypernym", "hyponym", "related"]


@dataclass(frozen=True)
class Likeness:
    """How like one name another is.

    Attributes:
        name: the other name (of the vocabulary asked about).
        similarity: Lin similarity of their closest senses, discounted as the module says (0..1].
        relation: ``synonym`` (a shared sense), ``hypernym`` (the other is a kind above: a teddy bear's
            plaything), ``hyponym`` (a kind below) or ``related`` (a common hypernym only).
    """

    name: str
    similarity: float
    relation: Relation


class Lexicon:
    """Names, their senses and the senses' hypernyms, as scripts/derive_lexicon.py wrote them.

    Args:
        document: the decoded lexicon.json: ``{"source", "root", "synsets": [[name, lemmas, parents]],
            "senses": {lemma: [synset, ...]}}``, parents and senses by index, senses in WordNet's
            order for the lemma (commonest first).
    """

    def __init__(self, document: dict[str, Any]) -> None:
        self.source: str = document["source"]
        rows = document["synsets"]
        self._names: list[str] = [row[0] for row in rows]
        self._lemmas: list[list[str]] = [row[1] for row in rows]
        self._parents: list[list[int]] = [row[2] for row in rows]
        self._senses: dict[str, list[int]] = document["senses"]
        self._ancestors = lru_cache(maxsize=None)(self._ancestors_of)

    @cached_property
    def _content(self) -> list[float]:
        # Only similarity needs it: a look-up of senses and synonyms does not wait for it.
        return _information_content(self._parents)

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and self._lemma_of(name) is not None

    def senses(self, name: str) -> tuple[tuple[int, ...], bool]:
        """The senses of ``name`` (a :func:`~godhs_bt.reasoning.labels.clean_label` form), and
        whether they are its head's (a compound WordNet lacks, read as a kind of its head).

        A name is looked up as written, then as WordNet's lemma of the same letters written in one
        word or several (``hairdryer`` is ``hair_dryer``), then in the singular when it ends in an
        ``s`` the labels keep (``keys``).
        """
        if (own := self._lemma_of(name)) is not None:
            return tuple(self._senses[own]), False
        words = name.split("_")
        for start in range(1, len(words)):
            if (head := self._lemma_of("_".join(words[start:]))) is not None:
                return tuple(self._senses[head]), True
        return (), False

    def _lemma_of(self, name: str) -> str | None:
        for form in (name, name[:-1] if name.endswith("s") and not name.endswith("ss") else name):
            if form in self._senses:
                return form
            if (joined := self._joined.get(form.replace("_", ""))) is not None:
                return joined
        return None

    @cached_property
    def _joined(self) -> dict[str, str]:
        # Lemmas by their letters alone; the first lemma of a spelling wins (sorted, so stable).
        joined: dict[str, str] = {}
        for lemma in sorted(self._senses):
            joined.setdefault(lemma.replace("_", ""), lemma)
        return joined

    def synonyms(self, name: str) -> tuple[str, ...]:
        """The other lemmas of the first (commonest) sense of ``name``; none for a name WordNet lacks.

        Only the first sense: a word's rare senses make synonyms of things nobody means ("cell" is a
        cellphone in one sense of five).
        """
        senses = self._senses.get(name, ())
        return tuple(lemma for lemma in self._lemmas[senses[0]] if lemma != name) if senses else ()

    def sense_name(self, sense: int) -> str:
        """A sense's WordNet name (``teddy.n.01``)."""
        return self._names[sense]

    def _ancestors_of(self, sense: int) -> dict[int, int]:
        # Every hypernym of a sense (itself included) with its distance, breadth first.
        distance = {sense: 0}
        frontier = [sense]
        while frontier:
            following = []
            for node in frontier:
                for parent in self._parents[node]:
                    if parent not in distance:
                        distance[parent] = distance[node] + 1
                        following.append(parent)
            frontier = following
        return distance

    def _own_content(self, sense: int, by_head: bool) -> float:
        # A compound read by its head is an unnamed kind of it: halfway to a leaf's content of 1.
        content = self._content[sense]
        return (content + 1.0) / 2 if by_head else content

    def _pair(self, a: int, b: int, head_a: bool, head_b: bool) -> tuple[float, Relation]:
        up_a, up_b = self._ancestors(a), self._ancestors(b)
        common = max((self._content[c] for c in up_a.keys() & up_b.keys()), default=0.0)
        total = self._own_content(a, head_a) + self._own_content(b, head_b)
        score = min(1.0, 2 * common / total) if total > 0 else 0.0
        relation: Relation = "related"
        if a == b:
            relation = "synonym" if head_a == head_b else ("hypernym" if head_a else "hyponym")
        elif b in up_a:
            relation = "hypernym"
        elif a in up_b:
            relation = "hyponym"
        return score, relation

    def likeness(self, name: str, other: str) -> Likeness | None:
        """How like ``name`` is ``other``, or None when either has no senses."""
        mine, head_a = self.senses(name)
        theirs, head_b = self.senses(other)
        if not mine or not theirs:
            return None
        best: tuple[float, Relation] = (0.0, "related")
        for rank, a in enumerate(mine):
            for their_rank, b in enumerate(theirs):
                score, relation = self._pair(a, b, head_a, head_b)
                score *= max(0.0, 1 - SENSE_DISCOUNT * (rank + their_rank))
                if score > best[0]:
                    best = (score, relation)
        return Likeness(other, round(best[0], 4), best[1])

    def most_like(
        self, name: str, vocabulary: Iterable[str], *, limit: int = 3, at_least: float = 0.0
    ) -> list[Likeness]:
        """The names of ``vocabulary`` most like ``name``, most similar first (then by name), at
        most ``limit`` and each at least ``at_least`` similar; ``name`` itself is left out."""
        found = [
            like
            for other in vocabulary
            if other != name
            and (like := self.likeness(name, other)) is not None
            and like.similarity >= at_least
        ]
        found.sort(key=lambda like: (-like.similarity, like.name))
        return found[:limit]


def _information_content(parents: list[list[int]]) -> list[float]:
    """Each sense's intrinsic information content (Seco et al. 2004), from its hyponym count.

    Hyponyms are counted along every path (a sense with two hypernyms counts under both), as the
    measure is usually computed on WordNet's tree-like noun hierarchy.
    """
    children: list[list[int]] = [[] for _ in parents]
    for sense, above in enumerate(parents):
        for parent in above:
            children[parent].append(sense)
    below = [0] * len(parents)
    # Post-order without recursion: a sense's count is its children's counts plus the children.
    done = [False] * len(parents)
    for root in range(len(parents)):
        if done[root]:
            continue
        stack = [(root, False)]
        while stack:
            sense, expanded = stack.pop()
            if expanded:
                below[sense] = sum(below[c] + 1 for c in children[sense])
                done[sense] = True
            elif not done[sense]:
                stack.append((sense, True))
                stack.extend((c, False) for c in children[sense] if not done[c])
    scale = math.log(len(parents))
    return [1.0 - math.log(1 + count) / scale for count in below]


@cache
def shipped() -> Lexicon:
    """The lexicon shipped with the package (read once, in about half a second)."""
    data = resources.files("godhs_bt.reasoning").joinpath("data").joinpath("lexicon.json.gz").read_bytes()
    return Lexicon(json.loads(gzip.decompress(data)))
