"""Calibration of the grounding threshold on a labelled set of word/label pairs.

The pair set (``test/data/grounding_pairs.json``) lists, per map label, words that must
ground to it (synonyms) and words that name no label at all. Positive pairs are
(synonym, its label); negative pairs are (synonym, every other label) and (unrelated
word, every label). The score of a pair is :func:`grounding.label_similarity`.

* :func:`roc_auc`: the probability that a random positive pair scores above a random
  negative one (ties count half), i.e. the ROC AUC of the score;
* :func:`youden_threshold`: the cut that maximises TPR - FPR (Youden's J), placed midway
  between the lowest accepted and the highest refused score at that cut.
"""

import json
import os

import numpy as np

from .grounding import label_similarity_matrix

#: the shipped pair set
PAIRS_PATH = os.path.normpath(
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "test", "data", "grounding_pairs.json")
)


def load_pairs(path=PAIRS_PATH):
    """``(labels, synonyms {label: [words]}, unrelated [words])`` of a pair-set file."""
    with open(path) as f:
        d = json.load(f)
    return list(d["labels"]), {k: list(v) for k, v in d["synonyms"].items()}, list(d["unrelated"])


def pair_scores(encoder, labels, synonyms, unrelated):
    """``(positive scores, negative scores)`` as float arrays."""
    words = [w for lab in labels for w in synonyms.get(lab, [])]
    owner = [lab for lab in labels for _ in synonyms.get(lab, [])]
    s = label_similarity_matrix(encoder, words + list(unrelated), labels)
    pos, neg = [], []
    for i, lab in enumerate(owner):
        for j, other in enumerate(labels):
            (pos if other == lab else neg).append(float(s[i, j]))
    neg.extend(float(v) for v in s[len(words) :].ravel())
    return np.asarray(pos), np.asarray(neg)


def roc_auc(pos, neg):
    """ROC AUC of scores (positives should score higher); ties count half."""
    pos, neg = np.asarray(pos, dtype=np.float64), np.asarray(neg, dtype=np.float64)
    greater = (pos[:, None] > neg[None, :]).mean()
    equal = (pos[:, None] == neg[None, :]).mean()
    return float(greater + 0.5 * equal)


def youden_threshold(pos, neg):
    """``(threshold, tpr, fpr)`` at the cut maximising TPR - FPR (scores >= threshold pass)."""
    scores = np.unique(np.concatenate([pos, neg]))
    best = None
    for k in range(1, scores.size):
        t = 0.5 * (scores[k - 1] + scores[k])
        tpr, fpr = float((pos >= t).mean()), float((neg >= t).mean())
        if best is None or tpr - fpr > best[1] - best[2] + 1e-12:
            best = (float(t), tpr, fpr)
    return best


def calibrate(encoder, path=PAIRS_PATH):
    """Figures of the pair set: auc, threshold, tpr, fpr, separation and pair counts."""
    labels, synonyms, unrelated = load_pairs(path)
    pos, neg = pair_scores(encoder, labels, synonyms, unrelated)
    t, tpr, fpr = youden_threshold(pos, neg)
    return {
        "auc": roc_auc(pos, neg),
        "threshold": t,
        "tpr": tpr,
        "fpr": fpr,
        "separation": float(np.median(pos) - np.median(neg)),
        "positives": int(pos.size),
        "negatives": int(neg.size),
    }
