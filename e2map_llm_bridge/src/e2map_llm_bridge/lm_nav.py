"""LM-Nav baseline's goal poses: the plan's landmarks -> poses of the best-matching graph nodes.

The plan is the same goal program as E2Map's (GoalSelector, the same model or offline rule
parser and the same checker); only the goal poses differ. LM-Nav has no spatial relations
and no metric map of objects, so each call becomes the pose (x, y, yaw) of one node of the
topological graph (topo_graph.py), in the plan's order:

* ``go_to(x)``, ``go_left_of(x)``, ``go_right_of(x)``, ``go_top_of(x)``, ``go_bottom_of(x)``:
  the node whose image best matches ``x`` (:func:`topo_graph.best_nodes`); the direction is
  dropped;
* ``go_between(a, b)``: the node whose image best matches both, i.e. the highest of
  min(similarity to a, similarity to b): the view where both landmarks are seen together.

Each Goal's ``clusters`` hold one Cluster per object word with no cells, its centroid at the
matched node's position and ``similarity`` its cosine, so the service response keeps its
format (object_centroids are the positions the landmarks were seen from).
"""

import numpy as np

from .errors import GoalError
from .goal_program import GOAL_APIS
from .goal_resolver import Goal
from .grounding import Cluster
from .topo_graph import best_nodes, similarity_matrix


def _cluster(word, node, similarity):
    return Cluster(
        word=word,
        cells=np.zeros(0, dtype=np.int64),
        centroid=(float(node["x"]), float(node["y"])),
        mean_similarity=float(similarity),
        similarity=float(similarity),
    )


class LmNavResolver(object):
    """``LmNavResolver(graph, text_encoder).resolve(plan, start_xy=None) -> [Goal]``."""

    def __init__(self, graph, text_encoder):
        self.graph = graph
        self.encoder = text_encoder
        similarity_matrix(graph, ["probe"], text_encoder)  # dimension check at start, not per request

    def resolve_call(self, api, objects):
        """One goal call -> Goal at a node's pose (GoalError on an unknown call)."""
        objects = list(objects)
        if api not in GOAL_APIS or len(objects) != GOAL_APIS[api]:
            raise GoalError("unknown goal API call %s(%s)" % (api, ", ".join(map(repr, objects))))
        if api == "go_between":
            sims = similarity_matrix(self.graph, objects, self.encoder)
            j = int(np.argmax(np.min(sims, axis=0)))
            node = self.graph.nodes[j]
            clusters = [_cluster(w, node, sims[k, j]) for k, w in enumerate(objects)]
        else:
            match = best_nodes(self.graph, objects, self.encoder)[0]
            node = match.node
            clusters = [_cluster(match.landmark, node, match.similarity)]
        return Goal(
            api=api, objects=objects, x=float(node["x"]), y=float(node["y"]), yaw=float(node["yaw"]), clusters=clusters
        )

    def resolve(self, plan, start_xy=None):
        """Goals of a plan (Plan or list of (api, [objects])) in order; ``start_xy`` is unused
        (LM-Nav's matching does not depend on where the robot is)."""
        calls = plan.calls if hasattr(plan, "calls") else plan
        return [self.resolve_call(api, objects) for api, objects in calls]
