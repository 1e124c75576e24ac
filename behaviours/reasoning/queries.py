"""The language-model behaviours: InferRoom, SortRooms, ClassifyCarrier, SortCarriers, ReasonFeatures.

Each asks one query of the reasoning layer (:mod:`godhs_bt.reasoning`) in the background, as
:class:`~.ask.Ask` does, and writes the validated answer. Every query behaviour takes the answers
to choose from as ``candidates``, the name ``godhs-bt ask --candidates`` uses too. The sorting
behaviours also take the context the query carries to the model: ``SortRooms`` the labels seen in
each room (``room_objects``), ``SortCarriers`` the type of their ``room``, and both the candidates
already ``searched`` in vain, for a re-ranking after a failed search.
"""

from __future__ import annotations

from collections.abc import Iterable

from godhs_bt.params import Key, Param
from godhs_bt.reasoning.query import Query
from godhs_bt.vocabulary import FEATURES

from .ask import TIMEOUT, Ask

_TARGET = Param("target", str, "the object searched for")
_SEARCHED = Param(
    "searched", list, "the candidates already searched without finding the target (a re-ranking)", default=[]
)
_ROOM = Param("room", str, "the type of the room the carriers are in ('': not known)", default="")


def _labels(values: Iterable[object]) -> tuple[str, ...]:
    return tuple(str(v) for v in values)


def _room_objects_problem(value: dict[str, object]) -> str | None:
    if all(isinstance(labels, list) for labels in value.values()):
        return None
    return f"must map each room to a list of the labels seen in it, got {value!r}"


class InferRoom(Ask):
    """Ask which room type the objects seen in a room suggest; writes the room types, most likely first."""

    type_id = "InferRoom"
    kind = "infer_room"
    answer_key = "room_types"
    params = (
        Param("objects", list, "labels of the objects seen in the room"),
        Param("candidates", list, "the room types to choose from"),
        TIMEOUT,
    )
    keys = (
        Key("room_types", "write", "the room types, most likely first", default="{room_types}", log=True),
    )

    def query(self) -> Query:
        return Query(self.kind, _labels(self.p.candidates), objects=_labels(self.p.objects))


class SortRooms(Ask):
    """Ask in which order to search the rooms for the target; writes the rooms in that order."""

    type_id = "SortRooms"
    kind = "sort_rooms"
    answer_key = "ranking"
    params = (
        _TARGET,
        Param("candidates", list, "the rooms (their types or names) to order"),
        Param(
            "room_objects",
            dict,
            "the labels seen in each room, {room: [labels]} (the paper ranks rooms by them)",
            default={},
            check=_room_objects_problem,
        ),
        _SEARCHED,
        TIMEOUT,
    )
    keys = (Key("ranking", "write", "the rooms in search order", default="{room_ranking}", log=True),)

    def query(self) -> Query:
        room_objects = tuple((str(room), _labels(labels)) for room, labels in self.p.room_objects.items())
        return Query(
            self.kind,
            _labels(self.p.candidates),
            target=self.p.target,
            room_objects=room_objects,
            searched=_labels(self.p.searched),
        )


class ClassifyCarrier(Ask):
    """Ask which of the objects seen are carriers that could hold the target; writes them, likeliest first."""

    type_id = "ClassifyCarrier"
    kind = "classify_carriers"
    answer_key = "carriers"
    params = (_TARGET, Param("candidates", list, "labels of the objects seen, to classify"), _ROOM, TIMEOUT)
    keys = (
        Key(
            "carriers",
            "write",
            "the objects that are carriers for the target",
            default="{carriers}",
            log=True,
        ),
    )

    def query(self) -> Query:
        return Query(self.kind, _labels(self.p.candidates), target=self.p.target, room=self.p.room or None)


class SortCarriers(Ask):
    """Ask in which order to search the carriers for the target; writes the carriers in that order."""

    type_id = "SortCarriers"
    kind = "sort_carriers"
    answer_key = "ranking"
    params = (
        _TARGET,
        Param("candidates", list, "the carriers to order"),
        _ROOM,
        _SEARCHED,
        TIMEOUT,
    )
    keys = (Key("ranking", "write", "the carriers in search order", default="{carrier_ranking}", log=True),)

    def query(self) -> Query:
        return Query(
            self.kind,
            _labels(self.p.candidates),
            target=self.p.target,
            room=self.p.room or None,
            searched=_labels(self.p.searched),
        )


class ReasonFeatures(Ask):
    """Ask which features of a carrier to search for the target, in which order; writes them."""

    type_id = "ReasonFeatures"
    kind = "reason_features"
    answer_key = "features"
    params = (
        _TARGET,
        Param("carrier", str, "the carrier (its label)"),
        Param("candidates", list, "the carrier's features to choose from", default=list(FEATURES)),
        _ROOM,
        TIMEOUT,
    )
    keys = (Key("features", "write", "the features to search, in order", default="{features}", log=True),)

    def query(self) -> Query:
        # The carrier is the one object this question is about.
        return Query(
            self.kind,
            _labels(self.p.candidates),
            target=self.p.target,
            objects=(self.p.carrier,),
            room=self.p.room or None,
        )
