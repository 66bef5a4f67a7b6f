"""What ``--map`` accepts: an E2Map directory, its e2map.yaml, or a map_server YAML with
an objects.yaml beside it (a labelled scene such as config/maps/room).

A labelled scene is turned into an in-memory E2Map by :func:`synth_map.build_synthetic_map`
(per-cell text embeddings of the object labels with the encoder given), so grounding and
goal resolution work on it exactly as on a saved map.
"""

import os

import yaml

from .errors import MapFormatError

E2MAP_HEADER = "e2map.yaml"


def _is_map_server_yaml(path):
    try:
        with open(path) as f:
            d = yaml.safe_load(f)
    except (IOError, OSError, yaml.YAMLError):
        return False
    return isinstance(d, dict) and "image" in d and "resolution" in d


def map_kind(path):
    """``("e2map", directory)`` or ``("scene", directory)`` of a --map argument
    (MapFormatError naming what was expected otherwise)."""
    path = os.path.normpath(str(path))
    if os.path.isdir(path):
        if os.path.isfile(os.path.join(path, E2MAP_HEADER)):
            return "e2map", path
        if os.path.isfile(os.path.join(path, "objects.yaml")):
            return "scene", path
        raise MapFormatError(
            "%s: not an E2Map directory (no %s) and no labelled scene (no objects.yaml)" % (path, E2MAP_HEADER)
        )
    if not os.path.isfile(path):
        raise MapFormatError("%s: no such map file or directory" % path)
    directory = os.path.dirname(path) or "."
    if os.path.basename(path) == E2MAP_HEADER:
        return "e2map", directory
    if _is_map_server_yaml(path):
        if os.path.isfile(os.path.join(directory, "objects.yaml")):
            return "scene", directory
        raise MapFormatError("%s: a map_server YAML without an objects.yaml beside it (no object labels)" % path)
    raise MapFormatError("%s: neither an E2Map (%s) nor a map_server YAML" % (path, E2MAP_HEADER))


def load_map(path, make_encoder):
    """``(e2map, encoder)`` of a --map argument. ``make_encoder(hint)`` gives the text
    encoder: ``hint`` is the encoder name an E2Map was saved with, None for a labelled
    scene (which is then encoded with that encoder)."""
    kind, directory = map_kind(path)
    if kind == "e2map":
        from .e2map_io import load_e2map

        m = load_e2map(directory)
        return m, make_encoder(m.encoder)
    from .synth_map import build_synthetic_map

    encoder = make_encoder(None)
    return build_synthetic_map(directory, encoder), encoder
