"""Scripted raters: take a survey through its web application, as people do, with known choices.

They are for testing the instrument and the analysis, never a substitute for people: their
exports are published with source ``synthetic`` and every report labels them SYNTHETIC. Each
rater is a fresh browser session of Flask's test client: it reads the consent page, posts the
consent form with its CSRF token, then on every page reads the grasps in the order shown
(the checkboxes' order) and posts its choices, until the thank-you page.

A :class:`Cohort` chooses each grasp independently with a probability per planner (a rater
knows the key; people do not): ``{"a": 0.5, "b": 0.5}`` is the null control (no preference: the
paired test finds one no more often than its level), ``{"a": 0.7, "b": 0.3}`` a planted
preference the analysis must recover. Draws come from one seeded generator per rater, in the
order the grasps are shown.
"""

from __future__ import annotations

from dataclasses import dataclass
from html.parser import HTMLParser

import numpy as np

__all__ = ["Cohort", "FormFields", "take_survey"]


class FormFields(HTMLParser):
    """The CSRF token and the ``selected`` checkboxes' values (in page order) of a form."""

    def __init__(self) -> None:
        super().__init__()
        self.csrf: str | None = None
        self.grasps: list[str] = []

    def handle_starttag(self, tag, attrs) -> None:
        a = dict(attrs)
        if tag != "input":
            return
        if a.get("name") == "csrf_token":
            self.csrf = a.get("value")
        elif a.get("name") == "selected":
            self.grasps.append(a.get("value"))

    @classmethod
    def of(cls, html: str) -> FormFields:
        parser = cls()
        parser.feed(html)
        if parser.csrf is None:
            raise ValueError("the page has no csrf_token field; is it a survey form?")
        return parser


@dataclass(frozen=True)
class Cohort:
    """Scripted raters who select a grasp with probability ``p_select[planner]``.

    Parameters
    ----------
    name : str
    p_select : dict
        Planner name -> probability (0..1) that a rater selects one of its grasps.
    participants : int
    seed : int
    """

    name: str
    p_select: dict
    participants: int
    seed: int = 0

    def __post_init__(self) -> None:
        bad = {k: v for k, v in self.p_select.items() if not 0.0 <= float(v) <= 1.0}
        if bad or self.participants < 1:
            raise ValueError(f"cohort {self.name!r}: probabilities must be in [0, 1] and "
                             f"participants >= 1; got {dict(self.p_select)}, "
                             f"{self.participants}")  # fmt: skip


def _follow(client, response, limit: int = 5):
    """Follow redirects by hand (so every hop is checked) and return the final response."""
    for _ in range(limit):
        if response.status_code not in (301, 302, 303):
            return response
        response = client.get(response.headers["Location"])
    raise RuntimeError("the survey redirected more than 5 times in a row")


def take_survey(app, cohort: Cohort, key: dict[str, dict]) -> list[str]:
    """Every rater of ``cohort`` takes the survey served by ``app`` (a Flask app).

    Parameters
    ----------
    app : flask.Flask
        :func:`taskgrasp.survey.app.create_app` of the survey.
    cohort : Cohort
    key : dict
        ``grasp_id -> key row`` (:func:`taskgrasp.survey.build.load_key`).

    Returns
    -------
    list of str
        The ids of the grasps each rater selected, all raters in order (for checks).
    """
    chosen = []
    for k in range(cohort.participants):
        rng = np.random.default_rng([cohort.seed, k])
        client = app.test_client()
        page = client.get("/")
        form = FormFields.of(page.get_data(as_text=True))
        page = _follow(client, client.post("/start", data={"consent": "yes",
                                                          "csrf_token": form.csrf}))  # fmt: skip
        while page.status_code == 200 and page.request.path.startswith("/page/"):
            form = FormFields.of(page.get_data(as_text=True))
            draws = rng.random(len(form.grasps))
            picks = [g for g, u in zip(form.grasps, draws, strict=True)
                     if u < float(cohort.p_select[key[g]["planner"]])]  # fmt: skip
            chosen += picks
            page = _follow(client, client.post(page.request.path,
                                               data={"selected": picks, "comment": "",
                                                     "csrf_token": form.csrf}))  # fmt: skip
        if page.request.path != "/thanks":
            raise RuntimeError(
                f"scripted rater {k} of {cohort.name!r} ended on {page.request.path} "
                f"({page.status_code}), not /thanks"
            )
    return chosen
