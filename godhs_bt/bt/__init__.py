"""The behaviour-tree framework: tree specs, behaviour types, composites, the runner and its log.

Nothing here knows of a robot or a simulator: behaviours reach the world only
through the capabilities of :mod:`godhs_bt.capabilities`.

* :mod:`~godhs_bt.bt.spec`: loading and checking YAML tree specs into py_trees trees;
* :mod:`~godhs_bt.bt.registry`, :mod:`~godhs_bt.bt.behaviour`: behaviour types, their declared
  parameters, keys and capabilities (declared with :mod:`godhs_bt.params`);
* :mod:`~godhs_bt.bt.ranked_expansion`, :mod:`~godhs_bt.bt.decorators`: the composites and
  decorators godhs-bt adds to py_trees' own; :mod:`~godhs_bt.bt.leaves`: built-in leaves;
* :mod:`~godhs_bt.bt.runner`, :mod:`~godhs_bt.bt.episode_log`: ticking an episode and recording
  what happened (the kinds of events are :mod:`godhs_bt.events`);
* :mod:`~godhs_bt.bt.render`: the tree as text.

Ticking one node in a test is :mod:`godhs_bt.testing`'s harness.
"""
