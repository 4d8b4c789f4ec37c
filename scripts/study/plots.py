"""A study's views: the `plots:` and `pareto:` sections of a study file, checked.

parse_views(views, parts, where, lensvp) returns {'plots': [...], 'pareto': ...} for the study
dict (plan.json / study.json carry it to `lensvp report`).
"""


def parse_views(views, parts, where, lensvp=None):
    # (the checks and the defaults derived from the axes come with the report's plots)
    return {"plots": views.get("plots"), "pareto": views.get("pareto")}
