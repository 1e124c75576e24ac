"""Ranked expansion: one child per element of a ranked list, ticked in rank order, reordered live.

This is how GODHS walks its hierarchy: the rooms sorted by the language model,
then each room's carriers, then each carrier's features. The ranking lives on
the blackboard and may change while the search runs (new objects seen on the
way, a carrier searched without success); the expansion follows it.

Semantics (a selector with memory over a changing set of children):

* On start it builds one child per element of the ranking from a subtree
  template, with the loop variable bound to the element, and ticks them in rank
  order. It succeeds as soon as one child succeeds and fails when all have
  failed (or the ranking is empty).
* Before every tick, and after a child fails within a tick (it may have changed
  the ranking before failing), it compares the ranking on the blackboard with
  the one it last saw. Children not yet started are put in the new order;
  elements new to the ranking get children; elements dropped from it lose their
  child if it has not started. An element whose child cannot be built is
  reported once (an ``error`` event) and skipped while it stays in the ranking.
  The running child goes on, unless ``preempt`` is set and a pending child now
  ranks above it: then it is stopped and goes back among the pending ones.
  Children that already ran keep their place at the front.
* Every change is recorded as a :class:`Reorder` (tick, old order, new order,
  what changed and why), kept in ``reorders``, emitted as a ``reorder`` event
  and shown in the feedback message.

An element's identity is its ``id`` entry when it is a mapping, else its text.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator, Mapping
from dataclasses import asdict, dataclass
from typing import Any

import py_trees

from godhs_bt.errors import GodhsError
from godhs_bt.events import Error, Events, Reordering
from godhs_bt.params import Ref, walk_path

Status = py_trees.common.Status


@dataclass(frozen=True)
class Reorder:
    """One change of a ranked expansion's order.

    Attributes:
        tick: the tree tick in which the change was applied.
        node: the expansion's name.
        old: element IDs in child order before the change (ran, running, pending).
        new: element IDs in child order after the change.
        added: elements that got a child.
        removed: elements whose pending child was dropped.
        preempted: the element whose running child was stopped, if any.
        reason: what changed, in words, plus the ``reason`` entry of the blackboard if configured.
    """

    tick: int
    node: str
    old: list[str]
    new: list[str]
    added: list[str]
    removed: list[str]
    preempted: str | None
    reason: str

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def element_id(element: Any) -> str:
    """The identity of a ranking element: its ``id`` entry, or its text."""
    # Called for every element on every tick: plain text, the usual element, is its own ID
    # without the Mapping ABC check, which is slow.
    if type(element) is str:
        return element
    if isinstance(element, (dict, Mapping)) and "id" in element:
        return str(element["id"])
    if isinstance(element, (str, int, float, bool)):
        return str(element)
    return json.dumps(element, sort_keys=True, default=str)


class _RankingError(Exception):
    pass


def _type_name(value: Any) -> str:
    """The plain type of a value (``dict`` for the line-numbered mappings of a spec file)."""
    for base in (bool, str, int, float, dict, list, tuple, set):
        if isinstance(value, base):
            return base.__name__
    return type(value).__name__


class RankedExpansion(py_trees.composites.Selector):
    """One child per element of a ranked blackboard list, in rank order (see the module docstring).

    Args:
        name: the node name.
        ranking: the blackboard entry holding the ranked list.
        build_child: builds the subtree for one element.
        preempt: stop the running child when a pending one overtakes it.
        reason: an optional blackboard entry whose text explains the latest re-ranking.
        preview: a child shown before the first tick (by ``render``), dropped when it starts.
    """

    # Ticked while its child runs, it re-reads its ranking from the blackboard, which no one
    # writes while the tree is not ticked: the runner may skip such ticks (godhs_bt.bt.skipping).
    inert_while_running = True

    def __init__(
        self,
        name: str,
        ranking: Ref,
        build_child: Callable[[Any], py_trees.behaviour.Behaviour],
        preempt: bool = False,
        reason: Ref | None = None,
        preview: py_trees.behaviour.Behaviour | None = None,
    ) -> None:
        super().__init__(name, memory=True)
        self.ranking = ranking
        self.build_child = build_child
        self.preempt = preempt
        self.reason = reason
        self.reorders: list[Reorder] = []
        self.events = Events()
        self._setup_kwargs: dict[str, Any] = {}
        self.bb = self.attach_blackboard_client(name=name)
        self.bb.register_key(ranking.key, access=py_trees.common.Access.READ)
        if reason is not None:
            self.bb.register_key(reason.key, access=py_trees.common.Access.READ)
        self._reset()
        if preview is not None:
            self.add_child(preview)

    def _reset(self) -> None:
        self._by_id: dict[str, py_trees.behaviour.Behaviour] = {}
        self._order: list[str] = []
        self._done: list[str] = []
        self._running: str | None = None
        self._ranking_broken = False
        # Elements whose child could not be built: not retried (and not reported again)
        # while they stay in the ranking.
        self._unbuildable: set[str] = set()

    # -- py_trees life cycle -------------------------------------------------------------------

    def setup(self, **kwargs: Any) -> None:
        """Keep what the tree hands down, to set up the children built while running."""
        super().setup(**kwargs)
        self._setup_kwargs = kwargs
        events = kwargs.get("events")
        if events is not None:
            self.events = events

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            self.initialise()
            try:
                self._start(self._read_ranking())
            except _RankingError as exc:
                self._fail(str(exc))
                yield self
                return
        else:
            self._refresh()

        while True:
            child = self._next_child()
            if child is None:
                self.current_child = self.children[-1] if self.children else None
                tried = len(self._done)
                self.stop(Status.FAILURE)
                self.feedback_message = f"all {tried} failed" if tried else "the ranking is empty"
                yield self
                return
            self.current_child = child
            yield from child.tick()
            child_id = self._id_of(child)
            if child.status == Status.RUNNING:
                self._running = child_id
                self.status = Status.RUNNING
                self.feedback_message = self._describe()
                yield self
                return
            self._running = None
            if child.status == Status.SUCCESS:
                self.stop(Status.SUCCESS)
                self.feedback_message = f"succeeded with {child_id}"
                yield self
                return
            self._done.append(child_id)
            # The child may have changed the ranking before it failed (a carrier searched in
            # vain): the next child is picked from the ranking as it is now.
            self._refresh()

    def stop(self, new_status: Status = Status.INVALID) -> None:
        if new_status == Status.INVALID:
            self._running = None
        super().stop(new_status)

    # -- state ---------------------------------------------------------------------------------

    @property
    def order(self) -> list[str]:
        """Element IDs in child order: those that ran, the running one, then the pending ones."""
        return [self._id_of(c) for c in self.children if c in self._by_id.values()]

    @property
    def pending(self) -> list[str]:
        """Element IDs not started yet, in rank order."""
        # Read on every tick (for the feedback message): a set keeps it linear in the ranking.
        done = set(self._done)
        by_id, running = self._by_id, self._running
        return [i for i in self._order if i in by_id and i not in done and i != running]

    def _id_of(self, child: py_trees.behaviour.Behaviour) -> str:
        # Most ticks tick the running child; a node has one parent, so it is under one ID only.
        running = self._running
        if running is not None and self._by_id.get(running) is child:
            return running
        for element, node in self._by_id.items():
            if node is child:
                return element
        return child.name

    def _next_child(self) -> py_trees.behaviour.Behaviour | None:
        if self._running is not None:
            return self._by_id[self._running]
        pending = self.pending
        return self._by_id[pending[0]] if pending else None

    def _read_ranking(self) -> list[Any]:
        try:
            value = self.bb.get(self.ranking.key)
        except KeyError:
            raise _RankingError(f"{self.name}: the ranking {self.ranking} is not on the blackboard") from None
        if self.ranking.path:
            try:
                value = walk_path(value, self.ranking.path, f"{self.name}: the ranking {self.ranking}")
            except GodhsError as exc:
                raise _RankingError(str(exc)) from None
        if not isinstance(value, (list, tuple)):
            raise _RankingError(
                f"{self.name}: the ranking {self.ranking} must be a list, got {_type_name(value)}"
            )
        return list(value)

    def _refresh(self) -> None:
        """Follow the ranking on the blackboard; a broken ranking keeps the last order."""
        try:
            elements = self._read_ranking()
        except _RankingError as exc:
            if not self._ranking_broken:
                self.events.emit(Error(node=self.name, message=f"{exc}; keeping the last order"))
            self._ranking_broken = True
        else:
            self._ranking_broken = False
            self._sync(elements)

    def _start(self, elements: list[Any]) -> None:
        self.remove_all_children()
        self._reset()
        for element_key, element in self._unique(elements):
            self._add(element_key, element)
        self._order = [i for i in self._by_id]
        self.feedback_message = self._describe()

    def _unique(self, elements: list[Any]) -> list[tuple[str, Any]]:
        ids = [element_id(element) for element in elements]
        if len(set(ids)) == len(ids):  # the usual case, checked on every tick
            return list(zip(ids, elements, strict=True))
        seen: dict[str, Any] = {}
        for key, element in zip(ids, elements, strict=True):
            seen.setdefault(key, element)
        return list(seen.items())

    def _add(self, element_key: str, element: Any) -> bool:
        try:
            child = self.build_child(element)
        except GodhsError as exc:
            self.events.emit(
                Error(node=self.name, message=f"cannot build the child for {element_key}: {exc}")
            )
            self._unbuildable.add(element_key)
            return False
        child.name = f"{child.name}[{element_key}]"
        for node in child.iterate():
            node.setup(**self._setup_kwargs)
        self.add_child(child)
        self._by_id[element_key] = child
        return True

    def _sync(self, elements: list[Any]) -> None:
        unique = self._unique(elements)
        new_ids = [i for i, _ in unique]
        self._unbuildable &= set(new_ids)
        if [i for i in new_ids if i not in self._unbuildable] == self._order:
            return
        old_display = self.order
        old_pending = self.pending
        added = [
            i for i, e in unique if i not in self._by_id and i not in self._unbuildable and self._add(i, e)
        ]
        removed = [i for i in old_pending if i not in new_ids]
        for element_key in removed:
            self.remove_child(self._by_id.pop(element_key))
        self._order = [i for i in new_ids if i in self._by_id]
        preempted = self._maybe_preempt(new_ids)
        ran = [self._by_id[i] for i in self._done if i in self._by_id]
        running = [self._by_id[self._running]] if self._running is not None else []
        self.children[:] = ran + running + [self._by_id[i] for i in self.pending]
        new_display = self.order
        if new_display == old_display and not added and not removed and preempted is None:
            return
        reorder = Reorder(
            tick=self.events.tick,
            node=self.name,
            old=old_display,
            new=new_display,
            added=added,
            removed=removed,
            preempted=preempted,
            reason=self._explain(old_pending, self.pending, added, removed, preempted),
        )
        self.reorders.append(reorder)
        self.events.emit(Reordering(**{k: v for k, v in reorder.as_dict().items() if k != "tick"}))

    def _maybe_preempt(self, new_ids: list[str]) -> str | None:
        running = self._running
        if not self.preempt or running is None:
            return None
        pending = self.pending
        overtaken = running not in new_ids or (pending and new_ids.index(pending[0]) < new_ids.index(running))
        if not overtaken:
            return None
        self._by_id[running].stop(Status.INVALID)
        self._running = None
        if running not in new_ids:
            self.remove_child(self._by_id.pop(running))
        return running

    def _explain(
        self,
        old_pending: list[str],
        new_pending: list[str],
        added: list[str],
        removed: list[str],
        preempted: str | None,
    ) -> str:
        parts = []
        # An element moved up when it overtook others still pending (not when it only moved
        # because an element before it was dropped); the positions shown are the real ones.
        kept_old = [i for i in old_pending if i in new_pending]
        kept_new = [i for i in new_pending if i in old_pending]
        for element in kept_new:
            if kept_new.index(element) < kept_old.index(element):
                before, after = old_pending.index(element), new_pending.index(element)
                parts.append(f"{element} moved up from {before + 1} to {after + 1} of the pending")
        if added:
            parts.append("added " + ", ".join(added))
        if removed:
            parts.append("removed " + ", ".join(removed))
        if preempted is not None:
            parts.append(f"preempted {preempted}")
        text = f"{self.ranking} changed: " + ("; ".join(parts) if parts else "new order")
        if self.reason is not None:
            try:
                why = walk_path(self.bb.get(self.reason.key), self.reason.path, str(self.reason))
            except (KeyError, GodhsError):
                why = None
            if why:
                text += f" ({why})"
        return text

    def _describe(self) -> str:
        text = f"{len(self._done)} done"
        if self._running is not None:
            text += f", running {self._running}"
        pending = self.pending
        if pending:
            text += ", next: " + " > ".join(pending[:6]) + (" > ..." if len(pending) > 6 else "")
        if self.reorders and self.reorders[-1].tick == self.events.tick:
            text += f" | reordered: {self.reorders[-1].reason}"
        return text

    def _fail(self, message: str) -> None:
        self.remove_all_children()
        self._reset()
        self.events.emit(Error(node=self.name, message=message))
        self.stop(Status.FAILURE)
        self.feedback_message = message
