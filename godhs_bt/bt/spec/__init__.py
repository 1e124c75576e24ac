"""Tree specs: YAML documents that wire registered behaviour types into py_trees trees.

A spec names its trees; one of them is the main tree, the others are subtrees
that nodes instantiate with explicit parameters::

    version: 1
    main: main
    blackboard: {target: orange, rooms: [kitchen, bedroom]}
    world: {type: fake, places: {...}}
    trees:
      main:
        root:
          ranked:
            name: Rooms
            over: "{rooms}"
            as: room
            child: {subtree: {ref: search_room, params: {room: "{room}"}}}
      search_room:
        params: [room, {duration_s: 2.0}]
        root:
          GoToPlace: {place: "{room}"}

Every node is a mapping with one key, its kind: a composite (``sequence``,
``selector``, ``parallel``), a decorator (``retry``, ``timeout``, ...), a
``subtree`` reference, a ``ranked`` expansion, or a behaviour type ID from the
registry. A bare type ID (``- Success``) is a leaf without parameters.

Values written ``{key}`` are blackboard references, resolved when the node
ticks. Inside a subtree, ``{name}`` is one of the subtree's parameters when it
declares one by that name (the caller's value or reference is substituted),
otherwise a key private to that subtree instance; ``{/key}`` is always the
global entry. In a ranked expansion's template, ``{<as>}`` is the element.

Everything is checked at load: :func:`load_spec` builds the main tree (and the
trees that take no parameters) once and raises :class:`~godhs_bt.errors.SpecError`
with the file, line, node path and valid choices at the first problem. Only
``yaml.safe_load`` semantics are used; nothing in a spec is evaluated as code.
"""

from godhs_bt.bt.spec.document import (
    Loader,
    Spec,
    SpecSource,
    TreeDef,
    bundled_trees,
    dispose,
    load_spec,
    loads_spec,
    resolve_spec_path,
)
from godhs_bt.bt.spec.kinds import KINDS, NODE_KINDS, NodeKind

__all__ = [
    "KINDS",
    "NODE_KINDS",
    "Loader",
    "NodeKind",
    "Spec",
    "SpecSource",
    "TreeDef",
    "bundled_trees",
    "dispose",
    "load_spec",
    "loads_spec",
    "resolve_spec_path",
]
