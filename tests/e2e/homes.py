"""Homes of a user's own that the end-to-end tests search."""

# A study of the user's own: a workbench and a stapler the catalogue does not have, beside a desk and
# a shelf it does.
WORKSHOP = """\
version: 1
name: workshop
start: [1.5, 2.5, 0.0]
rooms:
  - {id: shop, type: study, x: [0, 8], y: [0, 5]}
item_types:
  stapler: {shape: box, size_m: [0.16, 0.05, 0.07], rgba: [0.8, 0.1, 0.1], category: stationery}
carrier_models:
  workbench: {features: [top, bottom], size_m: [0.8, 1.6, 0.9], opening: none}
carriers:
  - {id: bench, model: workbench, room: shop, pose: [7.5, 2.5, 3.1416]}
  - {id: desk_1, model: desk, room: shop, pose: [4.0, 4.6, -1.5708]}
  - {id: shelf_1, model: shelf, room: shop, pose: [4.0, 0.22, 1.5708]}
items:
  - {type: stapler, carrier: bench, feature: top}
  - {type: pen, carrier: desk_1, feature: top}
"""
