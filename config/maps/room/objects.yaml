# The sample room (tools/make_room_map.py): axis-aligned boxes, metres, map frame.
# labels.pgm holds label_names index + 1 per cell (0 = none), map_server row order.
frame_id: map
resolution: 0.05
size:
- 8.0
- 8.0
labels_image: labels.pgm
label_names:
- wall
- door
- picture
- table
- chair
- sofa
- refrigerator
- microwave
- tv
- plant
- cabinet
objects:
- name: wall
  center:
  - 4.0
  - 0.05
  size:
  - 8.0
  - 0.1
- name: wall
  center:
  - 4.0
  - 7.95
  size:
  - 8.0
  - 0.1
- name: wall
  center:
  - 0.05
  - 4.0
  size:
  - 0.1
  - 8.0
- name: wall
  center:
  - 7.95
  - 4.0
  size:
  - 0.1
  - 8.0
- name: wall
  center:
  - 5.5
  - 4.6
  size:
  - 0.1
  - 2.8
- name: door
  center:
  - 6.6
  - 0.05
  size:
  - 0.9
  - 0.1
- name: picture
  center:
  - 0.05
  - 3.5
  size:
  - 0.1
  - 0.8
- name: table
  center:
  - 3.2
  - 4.2
  size:
  - 1.2
  - 0.8
- name: chair
  center:
  - 3.2
  - 3.2
  size:
  - 0.5
  - 0.5
- name: sofa
  center:
  - 1.4
  - 6.9
  size:
  - 1.8
  - 0.8
- name: refrigerator
  center:
  - 7.45
  - 7.35
  size:
  - 0.7
  - 0.7
- name: microwave
  center:
  - 6.4
  - 7.7
  size:
  - 0.5
  - 0.4
- name: tv
  center:
  - 3.6
  - 7.8
  size:
  - 1.0
  - 0.2
- name: plant
  center:
  - 7.5
  - 0.6
  size:
  - 0.4
  - 0.4
- name: cabinet
  center:
  - 0.5
  - 0.6
  size:
  - 0.6
  - 0.8
