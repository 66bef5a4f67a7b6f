format: e2map
version: 2
frame_id: "map"
resolution: 0.05
origin: [-1.25, 0.5, 0.0]
width: 40
height: 30
feature_dim: 8
encoder: "all-MiniLM-L6-v2"
label_names: ["wall", "door"]
emotion:
  sigma0: 0.14142135623730953
  threshold: 0.0001
  temperature: 0.05
  sigma_max: 1.0
  rule: weber_fechner
  neighbours: 3
  score_min: 2.0
  score_max: 6.0
generation: 1
events: 1
journal: "journal.g1.log"
files:
  emotion: {name: "emotion.npy", bytes: 728, crc32: "561464eb"}
  emotion_cells: {name: "emotion_cells.npy", bytes: 328, crc32: "e12416fb"}
  feature_cells: {name: "feature_cells.npy", bytes: 816, crc32: "2eaa0811"}
  features: {name: "features.npy", bytes: 2880, crc32: "b653b5f3"}
  labels: {name: "labels.npy", bytes: 2528, crc32: "263731bb"}
  occupancy_pgm: {name: "occupancy.pgm", bytes: 1213, crc32: "73de2ab5"}
  occupancy_yaml: {name: "occupancy.yaml", bytes: 115, crc32: "396b356d"}
checksum: "6942506f"
