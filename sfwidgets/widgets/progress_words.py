"""The carousel's progress in plain words, from its progress dict (one place for the wording).

The dict is ``Family.progress()`` plus what the carousel measures after a build: ``built``,
``agreement`` and, when the family has it, ``balanced_accuracy`` (both against the oracle on
``samples`` uniform random blends). Without an oracle the only measure is the question
strategy's own: ``settled``, the share of candidate drawings it no longer doubts.
"""

from __future__ import annotations

#: agreement (and balanced accuracy) at which more answers change little: "you can stop"
STOP_AGREEMENT = 0.95
STOP_BALANCED = 0.90
#: the same for the strategy's own estimate, without an oracle
STOP_SETTLED = 0.95


def _pct(x: float) -> str:
    return f"{round(100 * x)} %"


def progress_words(p: dict, samples: int = 1000, has_oracle: bool = False) -> dict:
    """{"answered", "sure", "how", "next"}: sentences for a person who has not read the paper.

    answered: how many questions so far; sure: how sure the family is; how: how that is
    measured; next: what to do now (build, keep answering, or "you can stop now")."""
    n = int(p.get("answered") or 0)
    words = {"answered": f"{n} question{'s' if n != 1 else ''} answered.", "sure": "", "how": "", "next": ""}
    agreement, balanced = p.get("agreement"), p.get("balanced_accuracy")
    settled = p.get("settled")
    if p.get("done"):
        words["next"] = "No more questions: you can stop now (press Build if you have not since the last answer)."
    if isinstance(agreement, (int, float)):
        words["sure"] = f"The legal region agrees with the oracle on {_pct(agreement)} of random blends"
        if isinstance(balanced, (int, float)):
            words["sure"] += f" ({_pct(balanced)} balanced accuracy)"
        words["sure"] += "."
        words["how"] = f"Measured on {samples} random blends, each judged by the family's oracle" + (
            "; balanced accuracy counts legal and illegal blends equally."
            if isinstance(balanced, (int, float))
            else "."
        )
        good = agreement >= STOP_AGREEMENT and (not isinstance(balanced, (int, float)) or balanced >= STOP_BALANCED)
        if not words["next"]:
            words["next"] = (
                "You can stop now: more answers will change little."
                if good
                else "Keep answering, then press Build again to see the region improve."
            )
        return words
    if isinstance(settled, (int, float)) and 0 <= settled <= 1:
        words["sure"] = f"The question picker is sure about {_pct(settled)} of the candidate drawings."
        words["how"] = (
            "Its own estimate from your answers; after Build the oracle checks the region."
            if has_oracle
            else "Its own estimate from your answers (the family has no oracle to check against)."
        )
        if not words["next"]:
            if settled >= STOP_SETTLED:
                words["next"] = (
                    "You can stop now: press Build."
                    if not p.get("built")
                    else "You can stop now: the remaining questions change little."
                )
            else:
                words["next"] = "Keep answering" + (
                    ", then press Build to see the legal region." if not p.get("built") else ", then press Build again."
                )
    elif not words["next"]:
        words["next"] = "Answer the question above, then press Build to see the legal region."
    return words
