"""Tick cost of a tree loaded from a spec against the same tree built directly with py_trees.

The framework adds work on every tick: ``{key}`` parameters are resolved from
the blackboard, errors are turned into FAILURE, and ranked expansions compare
their ranking with the one they last saw. This benchmark puts a number on that
overhead so that it stays small (target: ratio <= 1.2).

One description of a 200-node tree is turned into both a YAML spec (loaded with
:func:`godhs_bt.bt.spec.loads_spec`) and a py_trees tree built by hand with the
closest py_trees classes: ``CheckBlackboardVariableValue`` for CheckBlackboard,
``SetBlackboardVariable`` for SetBlackboard (a ``{key}`` value becomes a
callable reading the blackboard, the py_trees idiom for a value known at tick
time) and a ``Selector(memory=True)`` over the same children for each ranked
expansion. Before timing, both trees are checked to have the same number of
nodes and to go through the same statuses, so the comparison is fair.

The root is a parallel with branches that never finish, so every round measures
steady-state ticking. The trees are ticked in alternating rounds in one process
and the medians are reported, so drifts of the machine hit both alike; the
median of the rounds' own ratios is reported too, as the figure least moved by
a busy machine.

Two more figures put the runner in context: the spec's tree ticked by
:meth:`godhs_bt.bt.runner.Episode.step` (which also records every status change
as an event), and the py_trees tree ticked by py_trees' own
``BehaviourTree.tick``, the tree manager the runner uses.
"""

from __future__ import annotations

import gc
import operator
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

import py_trees
import yaml

from godhs_bt.bench.report import Row, at_most, print_table, write_results
from godhs_bt.bt.ranked_expansion import RankedExpansion
from godhs_bt.bt.runner import reset_blackboard
from godhs_bt.bt.spec import dispose, loads_spec
from godhs_bt.session import Session

Status = py_trees.common.Status

NODES = 200
TARGET_RATIO = 1.2
# Both trees keep their entries in a namespace of their own, so that neither sees the other's writes.
SPEC_NS, PYTREES_NS = "spec", "pt"

_OPS: dict[str, Callable[[Any, Any], bool]] = {"eq": operator.eq, "ge": operator.ge}


@dataclass(frozen=True)
class Sizes:
    """How much to measure: spec loads, timing rounds, ticks per round, ticks compared for fairness."""

    loads: int
    rounds: int
    ticks: int
    warmup: int
    compare: int


# Many short rounds rather than a few long ones: on a busy machine a burst of load then spoils a
# few rounds of each tree, which the medians leave out.
FULL = Sizes(loads=15, rounds=40, ticks=500, warmup=500, compare=100)
QUICK = Sizes(loads=5, rounds=8, ticks=200, warmup=100, compare=50)


# ---------------------------------------------------------------------------------------------
# One description, two trees
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BB:
    """A ``{key}`` reference in a description, resolved at tick time in both trees."""

    key: str


@dataclass
class Node:
    """A node of the tree description: a composite, a decorator or a leaf, by its spec kind."""

    kind: str
    name: str
    args: dict[str, Any] = field(default_factory=dict)
    children: list[Node | Ranked] = field(default_factory=list)


@dataclass
class Ranked:
    """A ranked expansion over the blackboard list ``over``; ``template(item)`` builds one child.

    ``item(field)`` gives the element (``field=""``) or one of its fields: the spec's
    ``{as.field}`` reference when the spec is written, the value itself when py_trees is built.
    """

    name: str
    over: str
    var: str
    elements: list[Any]
    template: Callable[[Callable[[str], Any]], Node]
    preempt: bool = False


Description = Node | Ranked


def count_nodes(description: Description) -> int:
    """Nodes of the tree once every ranked expansion has built its children."""
    if isinstance(description, Ranked):
        per_child = count_nodes(description.template(lambda f: f))
        return 1 + per_child * len(description.elements)
    return 1 + sum(count_nodes(child) for child in description.children)


def _leaf(kind: str, name: str, **args: Any) -> Node:
    return Node(kind, name, args)


def _block(i: int) -> Node:
    """13 nodes: a guarded sequence of checks, writes, a retry and py_trees' timing leaves."""
    return Node(
        "failure_is_success",
        f"Guard{i}",
        children=[
            Node(
                "sequence",
                f"Steps{i}",
                {"memory": i % 2 == 0},
                [
                    _leaf("CheckBlackboard", f"Ready{i}", key="flag", value=True),
                    Node(
                        "selector",
                        f"Choose{i}",
                        {"memory": i % 2 == 1},
                        [
                            Node("inverter", f"Not{i}", children=[_leaf("Success", f"Yes{i}")]),
                            _leaf(
                                "CheckBlackboard", f"Level{i}", key="level", op="ge", value=BB("threshold")
                            ),
                            _leaf("Failure", f"No{i}"),
                        ],
                    ),
                    _leaf("SetBlackboard", f"Copy{i}", key=f"out{i}", value=BB("level")),
                    Node(
                        "retry",
                        f"Retry{i}",
                        {"attempts": 3},
                        [_leaf("SuccessEveryN", f"Every{i}", n=2 + i % 3)],
                    ),
                    _leaf("TickCounter", f"Count{i}", duration=1 + i % 3),
                    _leaf("Periodic", f"Cycle{i}", n=1 + i % 2),
                ],
            )
        ],
    )


def _group(g: int, blocks: list[Node | Ranked]) -> Node:
    if g % 2 == 0:
        return Node("parallel", f"Group{g}", {}, blocks)
    return Node("sequence", f"Group{g}", {"memory": False}, blocks)


def _try_item(item: Callable[[str], Any]) -> Node:
    # Every element but the active one fails its check; the active one runs for ever.
    return Node(
        "sequence",
        "Try",
        {"memory": False},
        [
            _leaf("CheckBlackboard", "Is", key="active", value=item("")),
            _leaf("SetBlackboard", "Mark", key="current", value=item("")),
            _leaf("Running", "Work"),
        ],
    )


def _visit_place(item: Callable[[str], Any]) -> Node:
    return Node(
        "sequence",
        "Visit",
        {"memory": True},
        [
            _leaf("CheckBlackboard", "At", key="goal", value=item("id")),
            _leaf("SetBlackboard", "Seen", key="seen", value=item("")),
            Node("inverter", "Busy", children=[_leaf("Running", "Search")]),
        ],
    )


_ENTRIES: dict[str, Any] = {
    "flag": True,
    "level": 5,
    "threshold": 3,
    "items": [f"e{i}" for i in range(6)],
    "active": "e5",
    "places": [{"id": f"p{i}", "score": round(1.0 - i / 10, 2)} for i in range(4)],
    "goal": "p3",
}


def blackboard(ns: str) -> dict[str, Any]:
    """The entries the trees read, under ``/ns/``; the trees write only other keys, never these."""
    return {f"/{ns}/{key}": value for key, value in _ENTRIES.items()}


def description(nodes: int = NODES) -> Node:
    """The benchmark tree: a parallel over two ranked expansions and groups of blocks, ``nodes`` in all."""
    branches: list[Description] = [
        Ranked("Items", "items", "item", _ENTRIES["items"], _try_item),
        Ranked("Places", "places", "place", _ENTRIES["places"], _visit_place, preempt=True),
    ]
    left = nodes - 1 - sum(count_nodes(b) for b in branches)
    block_size = count_nodes(_block(0))
    index = g = 0
    while left >= 1 + 3 * block_size:
        branches.append(_group(g, [_block(index + k) for k in range(3)]))
        index, g, left = index + 3, g + 1, left - 1 - 3 * block_size
    while left >= block_size:
        branches.append(_block(index))
        index, left = index + 1, left - block_size
    if left == 1:
        branches.append(_leaf("Success", "Tail"))
    elif left > 1:
        tail: list[Description] = [_leaf("Success", f"Tail{k}") for k in range(left - 1)]
        branches.append(Node("sequence", "Tail", {"memory": False}, tail))
    root = Node("parallel", "Root", {}, branches)
    if count_nodes(root) != nodes:
        raise AssertionError(f"the description has {count_nodes(root)} nodes, not {nodes}")
    return root


# -- the spec ---------------------------------------------------------------------------------


def _spec_value(value: Any, ns: str) -> Any:
    return "{" + f"{ns}/{value.key}" + "}" if isinstance(value, BB) else value


def _spec_node(node: Description, ns: str) -> dict[str, Any]:
    if isinstance(node, Ranked):
        item = partial(lambda var, f: "{" + var + ("." + f if f else "") + "}", node.var)
        return {
            "ranked": {
                "name": node.name,
                "over": "{" + f"{ns}/{node.over}" + "}",
                "as": node.var,
                "preempt": node.preempt,
                "child": _spec_node(node.template(item), ns),
            }
        }
    body: dict[str, Any] = {"name": node.name}
    if node.kind in ("sequence", "selector"):
        body["memory"] = node.args["memory"]
        body["children"] = [_spec_node(c, ns) for c in node.children]
    elif node.kind == "parallel":
        body["policy"] = "success_on_all"
        body["children"] = [_spec_node(c, ns) for c in node.children]
    elif node.kind in ("inverter", "failure_is_success", "retry"):
        body.update(node.args)
        body["child"] = _spec_node(node.children[0], ns)
    elif node.kind in ("CheckBlackboard", "SetBlackboard"):
        args = dict(node.args)
        body["key"] = "{" + f"{ns}/{args.pop('key')}" + "}"
        body.update({k: _spec_value(v, ns) for k, v in args.items()})
    else:
        body.update(node.args)
    return {node.kind: body}


def spec_text(root: Node, ns: str = SPEC_NS) -> str:
    """The YAML spec of the description."""
    document = {
        "version": 1,
        "description": f"The {NODES}-node tree of `godhs-bt bench ticks`.",
        "blackboard": {key.lstrip("/"): value for key, value in blackboard(ns).items()},
        "trees": {"main": {"root": _spec_node(root, ns)}},
    }
    return yaml.safe_dump(document, sort_keys=False, width=1000)


# -- py_trees ---------------------------------------------------------------------------------


def _pytrees_value(value: Any, name: str, ns: str, clients: list[Any]) -> Any:
    """A literal, or for a ``{key}`` a callable reading the key through a blackboard client of its own."""
    if not isinstance(value, BB):
        return value
    client = py_trees.blackboard.Client(name=f"{name}/value")
    client.register_key(f"/{ns}/{value.key}", access=py_trees.common.Access.READ)
    clients.append(client)
    return partial(client.get, f"/{ns}/{value.key}")


def _pytrees_node(node: Description, ns: str) -> py_trees.behaviour.Behaviour:
    if isinstance(node, Ranked):
        children = []
        for element in node.elements:
            item = partial(lambda e, f: e[f] if f else e, element)
            child = _pytrees_node(node.template(item), ns)
            child.name = f"{child.name}[{element['id'] if isinstance(element, dict) else element}]"
            children.append(child)
        return py_trees.composites.Selector(name=node.name, memory=True, children=children)
    kind, name, args = node.kind, node.name, node.args
    children = [_pytrees_node(c, ns) for c in node.children]
    if kind == "sequence":
        return py_trees.composites.Sequence(name=name, memory=args["memory"], children=children)
    if kind == "selector":
        return py_trees.composites.Selector(name=name, memory=args["memory"], children=children)
    if kind == "parallel":
        policy = py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=False)
        return py_trees.composites.Parallel(name=name, policy=policy, children=children)
    if kind == "inverter":
        return py_trees.decorators.Inverter(name=name, child=children[0])
    if kind == "failure_is_success":
        return py_trees.decorators.FailureIsSuccess(name=name, child=children[0])
    if kind == "retry":
        return py_trees.decorators.Retry(name=name, child=children[0], num_failures=args["attempts"])
    if kind in ("CheckBlackboard", "SetBlackboard"):
        clients: list[Any] = []
        value = _pytrees_value(args["value"], name, ns, clients)
        leaf: py_trees.behaviour.Behaviour
        if kind == "CheckBlackboard":
            check = py_trees.common.ComparisonExpression(
                variable=f"/{ns}/{args['key']}", value=value, operator=_OPS[args.get("op", "eq")]
            )
            leaf = py_trees.behaviours.CheckBlackboardVariableValue(name=name, check=check)
        else:
            leaf = py_trees.behaviours.SetBlackboardVariable(
                name=name, variable_name=f"/{ns}/{args['key']}", variable_value=value, overwrite=True
            )
        leaf.blackboards.extend(clients)  # so that dispose() releases them with the node's own
        return leaf
    if kind == "TickCounter":
        return py_trees.behaviours.TickCounter(
            name=name, duration=args["duration"], completion_status=Status.SUCCESS
        )
    if kind in ("SuccessEveryN", "Periodic"):
        return getattr(py_trees.behaviours, kind)(name=name, n=args["n"])
    return getattr(py_trees.behaviours, kind)(name=name)


def pytrees_tree(root: Node, ns: str = PYTREES_NS) -> py_trees.behaviour.Behaviour:
    """The description built directly with py_trees classes."""
    return _pytrees_node(root, ns)


# ---------------------------------------------------------------------------------------------
# Fairness checks
# ---------------------------------------------------------------------------------------------


def _signature(root: py_trees.behaviour.Behaviour, ranked_names: set[str]) -> tuple[str, ...]:
    # py_trees' selector with memory clears the children it has passed to INVALID, while the
    # ranked expansion leaves them FAILURE (the status view shows what failed): below a
    # ranked expansion the two are taken as one.
    statuses: list[str] = []

    def walk(node: py_trees.behaviour.Behaviour, below_ranked: bool) -> None:
        status = node.status
        if below_ranked and status == Status.INVALID:
            status = Status.FAILURE
        statuses.append(status.name)
        for child in node.children:
            walk(child, below_ranked or node.name in ranked_names)

    walk(root, False)
    return tuple(statuses)


def check_fair(
    spec_root: py_trees.behaviour.Behaviour, pytrees_root: py_trees.behaviour.Behaviour, ticks: int
) -> dict[str, Any]:
    """Tick both fresh trees ``ticks`` times; raise AssertionError unless they match node for node."""
    if ticks < 1:
        raise ValueError("compare at least one tick")
    ranked_names = {node.name for node in spec_root.iterate() if isinstance(node, RankedExpansion)}
    roots_spec, roots_pytrees = [], []
    for tick in range(1, ticks + 1):
        spec_root.tick_once()
        pytrees_root.tick_once()
        roots_spec.append(spec_root.status.name)
        roots_pytrees.append(pytrees_root.status.name)
        nodes_spec = sum(1 for _ in spec_root.iterate())
        nodes_pytrees = sum(1 for _ in pytrees_root.iterate())
        if nodes_spec != nodes_pytrees:
            raise AssertionError(
                f"tick {tick}: {nodes_spec} nodes from the spec, {nodes_pytrees} in py_trees"
            )
        if _signature(spec_root, ranked_names) != _signature(pytrees_root, ranked_names):
            raise AssertionError(f"tick {tick}: the trees' node statuses differ")
    if roots_spec != roots_pytrees:
        raise AssertionError("the root status sequences differ")
    if roots_spec[-1] != Status.RUNNING.name:
        raise AssertionError("the root finished; the benchmark must measure a running tree")
    return {
        "nodes_spec": nodes_spec,
        "nodes_pytrees": nodes_pytrees,
        "ticks_compared": ticks,
        "root_statuses": sorted(set(roots_spec)),
    }


# ---------------------------------------------------------------------------------------------
# Timing
# ---------------------------------------------------------------------------------------------


def _time_ticks(tick: Callable[[], Any], n: int) -> float:
    """Microseconds per call of ``tick`` over ``n`` calls."""
    gc.collect()  # so that no round pays for the garbage of the round before
    start = time.perf_counter()
    for _ in range(n):
        tick()
    return (time.perf_counter() - start) / n * 1e6


def _interleaved(candidates: dict[str, Callable[[], Any]], rounds: int, ticks: int) -> dict[str, list[float]]:
    """Microseconds per tick of each candidate in each round, ticked in rotating order."""
    names = list(candidates)
    samples: dict[str, list[float]] = {name: [] for name in names}
    for r in range(rounds):
        for name in names[r % len(names) :] + names[: r % len(names)]:
            samples[name].append(_time_ticks(candidates[name], ticks))
    return samples


def _paired(samples: dict[str, list[float]], a: str, b: str) -> float:
    # The two were timed in the same round, moments apart: their ratio is spared the drifts
    # of a shared machine that move both, which the ratio of the medians is not.
    return statistics.median(x / y for x, y in zip(samples[a], samples[b], strict=True))


def _setup(root: py_trees.behaviour.Behaviour) -> None:
    for node in root.iterate():
        node.setup()


def run(sizes: Sizes, nodes: int = NODES) -> dict[str, Any]:
    """Measure; returns the figures written to ``results/ticks.json``."""
    tree = description(nodes)
    text = spec_text(tree)
    entries = {**blackboard(SPEC_NS), **blackboard(PYTREES_NS)}

    loads_spec(text)  # the first load also imports the registry's modules
    load_ms = []
    for _ in range(sizes.loads):
        start = time.perf_counter()
        spec = loads_spec(text, label="ticks.yaml")
        load_ms.append((time.perf_counter() - start) * 1e3)

    reset_blackboard(entries)
    spec_root = spec.build()
    pytrees_root = pytrees_tree(tree)
    _setup(spec_root)
    _setup(pytrees_root)
    fairness = check_fair(spec_root, pytrees_root, sizes.compare)

    # The episode resets the blackboard when it is set up, to the same entries.
    runner_root = spec.build()
    session = Session(root=runner_root, blackboard=entries, llm=None)
    episode = session.episode
    episode.setup()

    # py_trees' own tree manager, as the runner uses it: it walks the whole tree after each
    # tick, which is part of the runner's figure but not of the framework's.
    pytrees_managed = py_trees.trees.BehaviourTree(pytrees_tree(tree))
    pytrees_managed.setup()

    candidates: dict[str, Callable[[], Any]] = {
        "spec": spec_root.tick_once,
        "pytrees": pytrees_root.tick_once,
        "runner": episode.step,
        "pytrees_tree": pytrees_managed.tick,
    }
    for tick in candidates.values():
        for _ in range(sizes.warmup):
            tick()
    samples = _interleaved(candidates, sizes.rounds, sizes.ticks)
    us = {name: statistics.median(values) for name, values in samples.items()}
    if runner_root.status != Status.RUNNING or spec_root.status != Status.RUNNING:
        raise AssertionError("a tree finished while it was timed")
    nodes_runner = sum(1 for _ in runner_root.iterate())
    if nodes_runner != fairness["nodes_spec"]:
        raise AssertionError(f"the runner's tree has {nodes_runner} nodes, not {fairness['nodes_spec']}")
    session.close()
    for root in (spec_root, runner_root, pytrees_root, pytrees_managed.root):
        dispose(root)

    return {
        "spec_load_ms": statistics.median(load_ms),
        "us_per_tick_spec": us["spec"],
        "us_per_tick_pytrees": us["pytrees"],
        "ratio": us["spec"] / us["pytrees"],
        "ratio_round_median": _paired(samples, "spec", "pytrees"),
        "us_per_tick_runner": us["runner"],
        "ratio_runner": us["runner"] / us["pytrees"],
        "us_per_tick_pytrees_tree": us["pytrees_tree"],
        "ratio_runner_to_pytrees_tree": us["runner"] / us["pytrees_tree"],
        "target_ratio": TARGET_RATIO,
        **fairness,
        "spec_lines": text.count("\n"),
        "sizes": {
            "loads": sizes.loads,
            "rounds": sizes.rounds,
            "ticks_per_round": sizes.ticks,
            "warmup_ticks": sizes.warmup,
        },
        "tick": "root.tick_once(); runner: Episode.step() without a world; "
        "pytrees_tree: py_trees.trees.BehaviourTree.tick",
    }


def rows(results: dict[str, Any]) -> list[Row]:
    """The figures, with their targets."""
    sizes = results["sizes"]
    per = f"median of {sizes['rounds']} rounds of {sizes['ticks_per_round']} ticks"
    figures: list[Row] = [
        ("spec_load_ms", results["spec_load_ms"], f"loads_spec of the spec text, median of {sizes['loads']}"),
        ("us_per_tick_spec", results["us_per_tick_spec"], f"tree from the spec, tick_once; {per}"),
        ("us_per_tick_pytrees", results["us_per_tick_pytrees"], f"same tree built with py_trees; {per}"),
        ("ratio", results["ratio"], "spec / py_trees", at_most(results["target_ratio"])),
        ("ratio_round_median", results["ratio_round_median"], "median of the rounds' spec / py_trees"),
        ("us_per_tick_runner", results["us_per_tick_runner"], "Episode.step, no world (adds status events)"),
        ("ratio_runner", results["ratio_runner"], "runner / py_trees"),
        (
            "us_per_tick_pytrees_tree",
            results["us_per_tick_pytrees_tree"],
            "py_trees tree, BehaviourTree.tick",
        ),
        (
            "ratio_runner_to_pytrees_tree",
            results["ratio_runner_to_pytrees_tree"],
            "runner / BehaviourTree.tick",
        ),
        ("nodes", results["nodes_spec"], f"py_trees tree: {results['nodes_pytrees']}"),
    ]
    return figures


def main(quick: bool, out_dir: Path, sizes: Sizes | None = None) -> int:
    """``godhs-bt bench ticks``: measure, write ``out_dir/ticks.json``, print the table."""
    results = run(sizes or (QUICK if quick else FULL))
    path = write_results("ticks", {"quick": quick, **results}, out_dir)
    print_table("ticks", rows(results), path)
    return 0
