"""The carriers the search walks: CarrierFeatures and MarkSearched.

* ``CarrierFeatures`` gives one carrier's class and the features its model has, the candidates of
  ``reason_features`` (Algorithm 1, lines 15-17).
* ``MarkSearched`` logs what the search starts (a carrier, a feature region) as a ``search``
  event, from which :func:`godhs_bt.metrics.search_rates` counts R_r, R_c and R_i.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.events import Search
from godhs_bt.params import Key, Param
from godhs_bt.vocabulary import FEATURES

if TYPE_CHECKING:
    from godhs_bt.mapping.instances import CarrierInstance, CarrierMap


def listed_carrier(node: Behaviour, carrier_id: str) -> tuple[CarrierMap | None, CarrierInstance | None]:
    """The carrier list of ``node``'s ``carriers`` key and the carrier ``carrier_id`` in it (None
    when there is no list or the carrier is not in it)."""
    carriers: CarrierMap | None = node.read("carriers", None)
    return carriers, carriers.instances.get(carrier_id) if carriers is not None else None


class CarrierFeatures(Behaviour):
    """One carrier's class and the features its model has (as the carrier list's models give them,
    a scene's own among them; all four for a class they lack): SUCCESS; FAILURE when the carrier is
    not in the list."""

    type_id = "CarrierFeatures"
    params = (Param("carrier", str, "the carrier's ID (fridge_1)"),)
    keys = (
        Key("carriers", "read", "the carrier list (CarrierMap)", default="{carrier_map}"),
        Key("label", "write", "the carrier's class (fridge)", default="{carrier_label}"),
        Key("features", "write", "the features its model has", default="{carrier_features}"),
    )

    def update(self) -> Status:
        carriers, instance = listed_carrier(self, self.p.carrier)
        if carriers is None or instance is None:
            known = ", ".join(sorted(carriers.instances)) if carriers is not None else "none"
            self.feedback_message = f"no carrier {self.p.carrier} in the carrier list; it holds {known}"
            return Status.FAILURE
        model = carriers.models.get(instance.label)
        features = list(model.features) if model is not None else list(FEATURES)
        self.write("label", instance.label)
        self.write("features", features)
        self.feedback_message = f"{self.p.carrier}: a {instance.label} ({', '.join(features)})"
        return Status.SUCCESS


class MarkSearched(Behaviour):
    """Log that the search starts a carrier (``level: carrier``, when its first feature inspection
    starts) or a feature region (``level: region``, when its first view pose is executed), as a
    ``search`` event with the carrier's ID, class and centre: what the metrics count. SUCCESS;
    FAILURE when the carrier is not in the list."""

    type_id = "MarkSearched"
    params = (
        Param("level", str, "what starts: a carrier or a feature region", choices=("carrier", "region")),
        Param("carrier", str, "the carrier's ID (fridge_1)"),
        Param("feature", str, "the feature, for a region", default=""),
    )
    keys = (Key("carriers", "read", "the carrier list (CarrierMap)", default="{carrier_map}"),)

    def update(self) -> Status:
        _, instance = listed_carrier(self, self.p.carrier)
        if instance is None:
            self.feedback_message = f"no carrier {self.p.carrier} in the carrier list"
            return Status.FAILURE
        centre = (instance.box_min[:2] + instance.box_max[:2]) / 2
        what = {"level": self.p.level, "carrier": self.p.carrier, "model": instance.label}
        if self.p.level == "region":
            what["feature"] = self.p.feature
        self.events.emit(Search(node=self.name, what=what, xy=[round(float(v), 3) for v in centre]))
        self.feedback_message = f"searching {self.p.carrier} {self.p.feature}".rstrip()
        return Status.SUCCESS
