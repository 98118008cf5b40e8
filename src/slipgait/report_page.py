"""The HTML page of ``reproduce``: a banner with the run's inputs, a table of contents, the claims
table first, then every figure and table in the paper's order under its paper label and a
caption, tables complete (scrollable) with numbers formatted. Rendered from the jinja2
template ``templates/report.html.j2``; computes nothing, reads what the pipeline wrote.
"""

from __future__ import annotations

import base64
import html
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
from markupsafe import Markup

from .figures.angle_sequence import angle_sequence_figure
from .figures.dfe import dfe_figure
from .figures.froude_hip import froude_hip_figure
from .figures.froude_range import froude_range_figure
from .figures.grf_transitions import grf_transitions_figure
from .figures.hopping import hopping_figure
from .figures.phase_difference import phase_difference_figure
from .figures.region_plane import region_plane_figure
from .figures.retraction import retracted_step_figure, retraction_figure
from .figures.robust_areas import robust_areas_figure
from .figures.section_s import section_s_figure
from .figures.seyfarth import (apex_return_maps_figure, apex_runs_figure,
                               return_map_surface_figure, stiffness_figure)
from .figures.survival import survival_figure
from .figures.transition_point import transition_point_figure
from .figures.transition_regions import transition_regions_figure
from .figures.viability import viability_figure
from .outputs import write_atomically


@dataclass(frozen=True)
class Output:
    """A figure or table of the report: the file stem the pipeline writes, its paper label, its
    caption and, for a figure, the function of ``slipgait.figures`` that draws it."""

    name: str
    label: str
    caption: str
    draws: Callable | None = None


@dataclass(frozen=True)
class Section:
    """A section of the report page: its anchor, title, the paper's reference and outputs."""

    anchor: str
    title: str
    reference: str
    outputs: tuple[Output, ...]


_SECTIONS = [
    ("model", "The model and the section S", "Appendix A, fig. SectionS",
     [("fig_SectionS", "Fig. SectionS.", "A walking and a running step of the fastest "
       "symmetric robust gaits at 840 J: the phases (single stance, double stance, flight) and "
       "the section S, single stance with the stance leg vertical, where each step starts and "
       "ends.",
       section_s_figure)]),
    ("robust", "Robust regions", "§3.1, fig. VxVblStbl",
     [("fig_VxVblStbl_abc", "Fig. VxVblStbl (a)–(c).", "Areas on S against energy, one curve "
       "per Δα (copper scale, small Δα dark): (a) robust running (dashed), walking (solid), "
       "grounded running (dash-dotted); (b) viable transitions to each robust gait; (c) the part "
       "of S covered by robust gaits and transitions, all gaits (dash-dotted) and walking and "
       "running (solid).",
       robust_areas_figure),
      ("fig_VxVblStbl_d", "Fig. VxVblStbl (d).", "Smallest and largest Froude number ω²·r0/g "
       "of robust walking (dashed) and running (solid) on S against energy, per Δα.",
       froude_range_figure),
      ("fig_VxVblStbl_efg", "Fig. VxVblStbl (e)–(g).", "Robust running (blue) and walking "
       "(magenta) in the (r, v_y) plane at 800, 830 and 840 J, viable transitions hatched, the "
       "apex of S starred, symmetric gaits on v_y = 0.",
       region_plane_figure),
      ("table_region_areas", "Region areas.", "Robust and transition areas as fractions of the "
       "feasible area of S, every energy and Δα."),
      ("table_largest_interval_refinement", "Largest admissible interval.", "The longest run "
       "of one gait's angles, refined around the state that attains it (angles and states 2, 5 "
       "and 10 times finer than the grid).")]),
    ("viability", "Viability regions", "Appendix, figs. Viability3 and Viability4",
     [("fig_Viability3", "Fig. Viability3.", "Viable running (left) and walking (right) from "
       "780 to 810 J, one copper shade per Δα, darker for smaller Δα (the set of a larger Δα "
       "lies inside and is drawn over it).",
       viability_figure),
      ("fig_Viability4", "Fig. Viability4.", "The same from 820 to 880 J.",
       viability_figure)]),
    ("transitions", "Walk–run transitions", "§3.2–3.3, figs. TrnstionRegion, DFE, "
     "GRFTransition, table StrategiesComp",
     [("fig_TrnstionRegion_a", "Fig. TrnstionRegion (a).", "Transition regions at 830 and "
       "840 J: robust regions filled, one-step robust → robust transitions hatched diagonally, "
       "entry to the non-robust transition region (mechanism 1) hatched horizontally and that "
       "region outlined; right, the constant-hip walk → run and run → walk transitions numbered "
       "as in the paper's text, a star on each state inside a transition region.",
       transition_regions_figure),
      ("fig_TrnstionRegion_b", "Fig. TrnstionRegion (b).", "Froude number against hip "
       "excursion (amplitude) of the symmetric robust gaits at 840 J; arrows (1) constant hip "
       "excursion, (2) constant Froude number, (3) fitted to the experiment, between the gaits "
       "each strategy picks.",
       froude_hip_figure),
      ("fig_DFE", "Fig. DFE.", "Hip excursion (blue) and duty factor (black) per step of the "
       "constant-hip (a) and constant-Froude (b) walk → run transitions: steady steps, the "
       "transition (shaded), steady steps.",
       dfe_figure),
      ("fig_GRFTransition", "Fig. GRFTransition.", "Vertical ground reaction force per leg, "
       "normalised by the weight, during the six transitions: rows constant Froude number, "
       "constant hip excursion, fitted to the experiment; columns walk → run and run → walk.",
       grf_transitions_figure),
      ("table_StrategiesComp", "Table StrategiesComp.", "The strategies against the "
       "experiment, each mark with the number behind it."),
      ("table_transition_lengths", "Transition lengths.", "For each strategy and direction, "
       "the lengths (transition steps before the target is held) of the transitions the "
       "planner makes when asked for exactly that many steps — the paper: 'at least from 3 to "
       "8 steps'."),
      ("table_symmetric_gaits_840J", "Symmetric gaits at 840 J.", "Every symmetric gait with "
       "its angle, speed, Froude numbers, hip amplitude and peak-to-peak excursion, duty factor, "
       "step length, period, stability multipliers (never differenced across an outcome "
       "boundary) and robustness at Δα = 1°.")]),
    ("hopping", "Hopping", "§3.4, fig. GRFHopping",
     [("fig_GRFHopping", "Fig. GRFHopping.", "(a) The one-step transition regions at 840 J "
       "with the two states the hopping cycle alternates; (b) the vertical ground reaction "
       "force per leg over two cycles, flight shaded.",
       hopping_figure)]),
    ("angles", "Angle of attack during transitions", "Appendix B, figs. angleW2R and angleR2W",
     [("fig_angleW2R", "Fig. angleW2R.", "Change of the angle of attack per step in the three "
       "walk → run transitions, relative to the angle of steady walking (appendix B). The "
       "paper's dotted experimental curve is not drawn: the measured angles of Ivanenko 2011 "
       "are not published as numbers.", angle_sequence_figure),
      ("fig_angleR2W", "Fig. angleR2W.", "The same for run → walk, relative to the target "
       "walking gait's angle; without the experimental curve.", angle_sequence_figure)]),
    ("phase", "Phase of the hip oscillation", "Appendix C, figs. TransPoint and PhaseDiff, "
     "table SummPhaseDiff",
     [("fig_TransPoint", "Fig. TransPoint.", "Hilbert analysis of a simulated walk → run "
       "transition: hip height and instantaneous frequency, whose peak marks the transition. "
       "The paper draws the experiment's hip height here; its recording is not published, so "
       "the simulated transition stands in.",
       transition_point_figure),
      ("fig_PhaseDiff", "Fig. PhaseDiff.", "Phase before and after the transition with the "
       "straight-line fits whose difference is the phase change.",
       phase_difference_figure),
      ("table_SummPhaseDiff", "Table SummPhaseDiff.", "Phase changes of our transitions, the "
       "central analysis choice and the band over the choices the paper does not state, beside "
       "the experiment.")]),
    ("beyond", "Beyond the paper", "",
     [("table_claims_by_preset", "Claims by preset.", "The numeric claims measured with this "
       "run's preset beside the paper preset (written only when another preset is chosen)."),
      ("table_touchdown_rule_sensitivity", "Touchdown-rule sensitivity.", "Robust areas and the "
       "transition energy under each swing-leg touchdown rule (quick grid)."),
      ("fig_beyond_montecarlo_survival", "Robustness by simulation.", "Walkers choosing noisy "
       "angles from the admissible intervals: the fraction still in the gait after each step, "
       "by where they started (inside ρ, in V ∖ ρ, outside V).",
       survival_figure),
      ("table_montecarlo_survival", "Monte Carlo survival.", "Survival after 100 steps per "
       "start class.")]),
    ("retraction", "Beyond the paper: swing-leg retraction", "the swing leg turns at ω from S "
     "until it lands (Seyfarth, Geyer & Herr 2003); ω = 0 is the paper's model",
     [("table_retraction_answers", "Retraction: the answers.", "Does retraction widen the "
       "robust regions, move the walk–run transition, widen the angles of self-stable "
       "symmetric running? Each answer in the sweep's numbers, at the paper's energies and "
       "Δα = 1°, on this run's grid."),
      ("fig_beyond_retraction", "Retraction: robustness against ω.", "(a)–(c) Robust walking, "
       "grounded running and running against energy, one curve per retraction rate ω (copper "
       "scale, slow dark); (d) the transition energy against ω; (e) the angles of attack on S "
       "of the self-stable symmetric running gaits against ω, one bar per energy (light: high "
       "energy); (f) how many self-stable symmetric gaits of each kind were found.",
       retraction_figure),
      ("table_retraction", "Retraction sweep.", "Per retraction rate and energy: robust areas, "
       "the angles and number of self-stable symmetric gaits, the transition energy."),
      ("fig_beyond_retraction_step", "A retracted step.", "One running step from the same "
       "state on S and angle of attack at each retraction rate: (a) the body's path and the new "
       "leg at touchdown; (b) the swing leg's angle from S until it lands.",
       retracted_step_figure)]),
]
"""The page's sections in the paper's order: (anchor, title, paper reference, outputs), each
output (name, paper label, caption[, drawing function])."""
SECTIONS = tuple(Section(anchor, title, reference, tuple(Output(*entry) for entry in entries))
                 for anchor, title, reference, entries in _SECTIONS)
"""The registry of the report's outputs: every figure and table the pipeline writes is here
(``report.Pipeline`` refuses any other), so none lands on the page without a section, a paper
label and a caption. Adding a report figure: draw it in ``figures/``, list it here, write it in
a stage of ``report.stages`` with ``pipeline.figure(name, ...)``."""
_SEYFARTH_SECTIONS = [
    ("seyfarth-runs", "Runs to steady state", "their Fig. 2: from y0 = 1.25 m at 5 m/s, the "
     "leg retracted (α_R = 60°, ω_R = 50 deg/s) and held",
     [("fig_seyfarth_2", "Fig. 2.", "Centre-of-mass paths from y0 = 1.25 m at 5 m/s, their "
       "monopod, the leg retracted and held (a; bars: the change of height from touchdown to "
       "take-off), the first 6 m expanded with the leg at each touchdown and, dotted red, the "
       "steady landing angle α0* (b held, c retracted), and the apex height before each step "
       "(d; dotted: the stable fixed point; ringed: the first step in steady state, every "
       "later apex within 1 cm). The held leg's angle is not in their caption: ours is 68°.",
       apex_runs_figure),
      ("table_seyfarth_runs", "Fig. 2's runs.", "Both runs step by step, in both stances."),
      ("table_seyfarth_steady_sensitivity", "Fig. 2's choices.", "The step from which each "
       "run is steady, their monopod, for steady bands of 0.5, 1 and 2 cm and angles within "
       "±1° of Fig. 2's every 0.2° (the held leg's angle and the band are not in their "
       "caption), 40 steps from y0 = 1.25 m; -1: the run never settles there.")]),
    ("seyfarth-maps", "Return maps and stable fixed points", "their Figs 3 and 4: the apex "
     "map at the energies of 5 and 3 m/s at 1 m, ω_R = 0, 25, 50 deg/s",
     [("fig_seyfarth_3", "Fig. 3.", "Return maps y_{i+1}(y_i) at the energy of 5 m/s at an "
       "apex of 1 m for ω_R = 0, 25, 50 deg/s, each at the least, middle and greatest α_R with "
       "a stable fixed point (dots), their monopod; black: a tracing from the highest "
       "attracted apex; grey: the identity.", apex_return_maps_figure),
      ("fig_seyfarth_4", "Fig. 4.", "As Fig. 3 at the energy of 3 m/s at 1 m.",
       apex_return_maps_figure),
      ("table_seyfarth_ranges", "Stable ranges.", "Per stance, speed and ω_R: the least and "
       "greatest α_R with a stable fixed point."),
      ("table_seyfarth_attraction", "Attraction.", "The characteristic maps' stable fixed "
       "points and the lowest and highest apexes they attract."),
      ("table_seyfarth_fixed_points", "Fixed points.", "Every fixed point of every scanned "
       "α_R, with its slope.")]),
    ("seyfarth-stiffness", "Leg stiffness", "their Fig. 5: a permanent change of the leg "
     "stiffness, from y0 = 1 m at 5 m/s",
     [("fig_seyfarth_5", "Fig. 5.", "(a) The least and greatest leg stiffness with a periodic "
       "run from y0 = 1 m at 5 m/s, per ω_R, α_R the middle of the stable range at 20 kN/m "
       "(dashed: the scan's ends); (b) the periodic run's landing angle against the stiffness, "
       "their monopod.", stiffness_figure),
      ("table_seyfarth_stiffness", "Fig. 5's scan.", "The landing angle of the periodic run "
       "at each scanned stiffness (empty: none).")]),
    ("seyfarth-surface", "The return-map surface", "their Fig. 6: the held leg at 5 m/s",
     [("fig_seyfarth_6", "Fig. 6.", "(a) Return maps of the held leg at several angles of "
       "attack α0, 68° red; (b) the next apex height over the apex height and α0, with the "
       "isolines y_{i+1} = 1, 1.5, 2 m (their 'optimal' control), their monopod.",
       return_map_surface_figure)]),
]
SEYFARTH_SECTIONS = tuple(Section(anchor, title, reference,
                                  tuple(Output(*entry) for entry in entries))
                          for anchor, title, reference, entries in _SEYFARTH_SECTIONS)
"""The registry of the Seyfarth reproduction's outputs (``seyfarth_report``), as
``SECTIONS``."""


@dataclass(frozen=True)
class Page:
    """Which paper a report page reproduces: its authors and title for the heading, the
    command that regenerates it, its sections and whether the claims have a numeric table."""

    authors: str
    title: str
    command: str
    sections: tuple[Section, ...]
    values: bool = True


PAPER_PAGE = Page("Martinez Salazar, Carbajal & Ivanenko", "Robustness: a new SLIP model "
                  "based criterion for gait transitions in bipedal locomotion",
                  "slipgait reproduce", SECTIONS)
SEYFARTH_PAGE = Page("Seyfarth, Geyer & Herr (2003)", "Swing-leg retraction: a simple control "
                     "model for stable running", "slipgait reproduce --paper seyfarth2003",
                     SEYFARTH_SECTIONS, values=False)
CLAIMS = Output("table_claims", "Claims.", "The paper's claims beside ours, each with its "
                "verdict.")
"""The claims table, shown first on the page rather than in a section."""
CLAIM_VALUES = Output("table_claim_values", "Claims as numbers.", "The claims that carry a "
                      "number: the paper's value, the tolerance, ours, whether it agrees.")
"""The numbers of the claims table, linked beside it."""
OUTPUTS = {output.name: output for section in SECTIONS + SEYFARTH_SECTIONS
           for output in section.outputs} | {
    output.name: output for output in (CLAIMS, CLAIM_VALUES)}
"""Every registered output by name."""
TEMPLATE = "report.html.j2"
VERDICTS = ("agrees", "differs", "not comparable", "resolution-sensitive")
"""The verdicts of the claims table, in the order the page counts them."""
PLURALS = {"agrees": "agree", "differs": "differ"}
"""The verdicts' verbs after a count other than one ("8 agree, 1 differs")."""


@dataclass(frozen=True)
class Item:
    """One figure or table on the page."""

    kind: str
    name: str
    label: str
    caption: str
    data: str = ""
    html: str = ""
    rows: int = 0
    netcdf: bool = False


def format_value(value) -> str:
    """A cell's text: 4 significant digits for real numbers (whole numbers from 10⁴ to 10⁷
    written out), |z| ∠ arg for complex ones, a dash for missing values, the text itself
    otherwise."""
    if isinstance(value, complex):
        return f"{abs(value):.4g} ∠ {math.degrees(math.atan2(value.imag, value.real)):.1f}°"
    if isinstance(value, float):
        if math.isnan(value):
            return "—"
        return f"{value:.0f}" if 1e4 <= abs(value) < 1e7 else f"{value:.4g}"  # 20000, not 2e+04
    return str(value)


def table_html(frame: pd.DataFrame, row_class: str | None = None) -> str:
    """The complete table as HTML, cells escaped, numbers right-aligned; ``row_class`` names a
    column whose value classes each row (the claims' verdict)."""
    head = "".join(f"<th>{html.escape(str(column))}</th>" for column in frame.columns)
    rows = []
    for record in frame.itertuples(index=False):
        values = dict(zip(frame.columns, record))
        css = f' class="{values[row_class].replace(" ", "-")}"' if row_class else ""
        cells = []
        for column, value in values.items():
            number = isinstance(value, (int, float, complex)) and not isinstance(value, bool)
            kind = "num" if number else str(column)
            cells.append(f'<td class="{html.escape(kind)}">{html.escape(format_value(value))}'
                         "</td>")
        rows.append(f"<tr{css}>{''.join(cells)}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table>"


def _item(path_by_name: dict, output: Output) -> Item | None:
    """The figure (PNG embedded) or table (CSV read back) ``output``, if it was written."""
    name, label, caption = output.name, output.label, output.caption
    if f"{name}.png" in path_by_name:
        data = base64.b64encode(path_by_name[f"{name}.png"].read_bytes()).decode()
        return Item("figure", name, label, caption, data=data)
    if f"{name}.csv" in path_by_name:
        frame = pd.read_csv(path_by_name[f"{name}.csv"])
        return Item("table", name, label, caption, html=Markup(table_html(frame)),
                    rows=len(frame), netcdf=f"{name}.nc" in path_by_name)
    return None


def _sections(files: list[Path], registry: tuple[Section, ...]) -> list[dict]:
    """The sections of ``registry`` with the registered outputs that were written."""
    path_by_name = {path.name: path for path in files}
    sections = []
    for section in registry:
        items = [item for output in section.outputs if (item := _item(path_by_name, output))]
        if items:
            sections.append({"anchor": section.anchor, "title": section.title,
                             "text": section.reference, "items": items})
    return sections


def render_report(path: Path, claims: pd.DataFrame, files: list[Path], stages: list[dict],
                  banner: list[tuple[str, str]], warnings: list[str],
                  inputs: list[tuple[str, dict]], log: str | None = None,
                  page: Page = PAPER_PAGE) -> Path:
    """Write the report page to ``path``.

    Parameters
    ----------
    path : Path
        The HTML file to write.
    claims : pandas.DataFrame
        The claims table (``claims.evaluate_claims``).
    files : list of Path
        Every figure (PNG) and table (CSV) the pipeline wrote.
    stages : list of dict
        Stage, status and seconds of each stage.
    banner : list of (str, str)
        Key facts of the run shown first (grid, preset, rule, version, time).
    inputs : list of (str, dict)
        Every input, by name (parameters, solver, grid): shown as a table each.
    log : str, optional
        Name of the log of failed stages beside the page, linked when given.
    warnings : list of str
        Lines a reader must see first (failed stages, interruption, preview grid).
    page : Page
        Which paper's page: its heading, command and sections (the paper's by default).
    """
    from jinja2 import Environment, PackageLoader, select_autoescape

    environment = Environment(loader=PackageLoader("slipgait", "templates"),
                              autoescape=select_autoescape(["html", "j2"]))
    row_class = "verdict" if "verdict" in claims.columns else None
    counts = (claims.verdict.value_counts().reindex(VERDICTS).dropna().astype(int).items()
              if row_class else [])
    verdicts = [(verdict, count, verdict if count == 1 else PLURALS.get(verdict, verdict))
                for verdict, count in counts]
    tables = [(name, Markup(table_html(pd.DataFrame({"input": list(values),
                                                      "value": list(values.values())}))))
              for name, values in inputs]
    page = environment.get_template(TEMPLATE).render(
        claims=Markup(table_html(claims, row_class)), claims_total=len(claims),
        verdicts=list(verdicts), sections=_sections(files, page.sections), page=page,
        stages=Markup(table_html(pd.DataFrame(stages))), banner=banner, warnings=warnings,
        inputs=tables, log=log)
    return write_atomically(path, lambda target: target.write_text(page, encoding="utf-8"))
