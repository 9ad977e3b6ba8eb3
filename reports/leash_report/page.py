"""HTML assembly: one self-contained index.html (inline CSS, no JavaScript) referencing the PNGs."""

import datetime
import html

from .metrics import fmt_number, metric_info, order_metrics
from .tables import fmt_ratio

CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 0 auto;
       max-width: 1250px; padding: 1em 2em 4em; color: #222; line-height: 1.45; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 2px solid #ddd; padding-bottom: 0.2em; margin-top: 2em; }
h3 { margin-top: 1.6em; }
code, .mono { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 0.92em; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; vertical-align: top; }
th { background: #f2f4f7; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.num .ci { display: block; color: #666; font-size: 0.85em; }
td.best { background: #e6f4ea; }
tr.group td { background: #fafafa; font-style: italic; color: #555; }
.banner { border-radius: 6px; padding: 0.7em 1em; margin: 1em 0; }
.banner.warn { background: #fff4e5; border: 1px solid #f0a030; }
.banner.error { background: #fdecea; border: 1px solid #d9534f; }
.banner.info { background: #eef5fc; border: 1px solid #7aa7d8; }
.banner h2 { border: none; margin: 0 0 0.3em; font-size: 1.1em; }
.ok { color: #1e7e34; font-weight: bold; } .bad { color: #b02a37; font-weight: bold; }
figure { margin: 1.2em 0 2em; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { color: #444; font-size: 0.92em; max-width: 1100px; }
ul.statements li { margin: 0.3em 0; }
nav ul { columns: 2; } .muted { color: #777; }
"""


def esc(text):
    return html.escape(str(text), quote=True)


class Page:
    """Accumulates HTML sections and writes the page."""

    def __init__(self, title):
        self.title = title
        self.parts = []
        self.toc = []
        self.toc_at = 0

    def mark_toc(self):
        """The table of contents goes here."""
        self.toc_at = len(self.parts)

    def add(self, text):
        self.parts.append(text)

    def section(self, anchor, title, level=2):
        if level == 2:
            self.toc.append((anchor, title))
        self.add(f'<h{level} id="{esc(anchor)}">{esc(title)}</h{level}>')

    def render(self):
        toc = "".join(f'<li><a href="#{esc(a)}">{esc(t)}</a></li>' for a, t in self.toc)
        return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                f"<title>{esc(self.title)}</title>\n<style>{CSS}</style>\n</head>\n<body>\n"
                + "\n".join(self.parts[:self.toc_at])
                + f"\n<nav><h2>Contents</h2><ul>{toc}</ul></nav>\n"
                + "\n".join(self.parts[self.toc_at:]) + "\n</body>\n</html>\n")


def header(page, results):
    ctx = results.context
    page.add(f"<h1>leash report: {esc(results.experiment)}</h1>")
    if results.description:
        page.add(f'<p class="description">{esc(results.description)}</p>')
    rows = [("experiment", results.experiment), ("git sha", ctx.get("git_sha", "")),
            ("build type", ctx.get("build_type", "")), ("host", ctx.get("host", "")),
            ("started at", ctx.get("started_at", ""))]
    if ctx.get("shard"):
        rows.append(("shard", ctx["shard"]))
    standard = {"git_sha", "build_type", "host", "started_at", "shard"}
    for key, value in ctx.items():  # whatever else the harness records (cpu, cores, command, ...)
        if key not in standard and isinstance(value, (str, int, float)) and not isinstance(value, bool):
            rows.append((key.replace("_", " "), value))
    seeds = sorted({c.seeds for c in results.cases})
    rows += [("cases", ", ".join(results.case_names)), ("variants", ", ".join(results.variant_names)),
             ("seeds per case", ", ".join(map(str, seeds))),
             ("results folder", results.root),
             ("report generated", datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"))]
    body = "".join(f"<tr><th>{esc(k)}</th><td class=\"mono\">{esc(v)}</td></tr>" for k, v in rows)
    page.add(f'<table class="context">{body}</table>')


def banners(page, results):
    ctx = results.context
    build = ctx.get("build_type", "")
    if build != "Release":
        page.add('<div class="banner warn" id="warn-build"><h2>Not a Release build</h2>'
                 f"<p>These results come from a <b>{esc(build or 'unknown')}</b> build. Accuracy metrics "
                 "are still valid, but runtime numbers are not representative; re-run from a Release "
                 "build before quoting them.</p></div>")
    sanitizers = ctx.get("sanitizers", "none")
    if sanitizers and sanitizers != "none":
        page.add('<div class="banner warn" id="warn-sanitizers"><h2>A sanitizer build</h2>'
                 f"<p>These results come from a binary built with the sanitizers <b>{esc(sanitizers)}</b>. "
                 "Accuracy metrics are still valid, but runtime numbers are several times slower, and by "
                 "different factors per component, so not even their ratios are representative.</p></div>")
    if not results.cases:
        page.add('<div class="banner warn" id="no-cases"><h2>No cases</h2><p>summary.json lists no '
                 "cases: nothing ran (or this shard received no jobs).</p></div>")
    failed = results.failed_runs()
    if failed:
        rows = "".join(f"<tr><td>{esc(c)}</td><td>{esc(v)}</td><td>{esc('' if s is None else s)}</td>"
                       f"<td class=\"mono\">{esc(e)}</td></tr>" for c, v, s, e in failed)
        page.add('<div class="banner error" id="failed-runs"><h2>'
                 f"{len(failed)} failed run{'s' if len(failed) != 1 else ''}</h2>"
                 "<p>Statistics below are over the runs that succeeded only (n in each cell).</p>"
                 "<table><tr><th>case</th><th>variant</th><th>seed</th><th>error (run.json)</th></tr>"
                 f"{rows}</table></div>")
    warned = results.run_warnings()
    if warned:
        rows = "".join(f"<tr><td>{esc(c)}</td><td>{esc(v)}</td><td>{esc(_seed_list(seeds))}</td>"
                       f"<td>{esc(m)}</td></tr>" for c, v, m, seeds in warned)
        page.add('<div class="banner warn" id="run-warnings"><h2>Warnings from the runs</h2>'
                 "<p>What runs skipped, could not score or had to assume (also in each run's log.txt).</p>"
                 "<table><tr><th>case</th><th>variant</th><th>seeds</th><th>warning</th></tr>"
                 f"{rows}</table></div>")
    if ctx.get("shard"):
        page.add('<div class="banner info"><h2>Partial results</h2>'
                 f"<p>This folder holds shard {esc(ctx['shard'])} of a sharded sweep only; merge the shards "
                 "for the full experiment.</p></div>")
    if results.warnings:
        items = "".join(f"<li class=\"mono\">{esc(w)}</li>" for w in results.warnings)
        page.add(f'<div class="banner warn" id="load-warnings"><h2>Problems reading per-run files</h2>'
                 f"<ul>{items}</ul></div>")


def _seed_list(seeds):
    """Seeds as ranges: '1-3, 7' for [1, 2, 3, 7]."""
    values = sorted(s for s in seeds if isinstance(s, int))
    parts, start, prev = [], None, None
    for v in values:
        if start is None:
            start = prev = v
        elif v == prev + 1:
            prev = v
        else:
            parts.append(f"{start}" if start == prev else f"{start}-{prev}")
            start = prev = v
    if start is not None:
        parts.append(f"{start}" if start == prev else f"{start}-{prev}")
    return ", ".join(parts)


def statements_section(page, statements):
    if not statements:
        return
    page.section("statements", "What the numbers say")
    page.add("<p>Generated from the numbers over seeds (the mean unless the metric registry names another "
             "headline): a variant \"beats\" another when its value is better in the metric's direction, and "
             "the note says whether the 95 % confidence intervals of the means over seeds separate them.</p>")
    items = "".join(f'<li class="statement" data-case="{esc(s.case)}" data-metric="{esc(s.metric)}" '
                    f'data-winner="{esc(s.winner or "")}">{esc(s.text)}</li>' for s in statements)
    page.add(f'<ul class="statements">{items}</ul>')


def paper_section(page, comparison):
    if comparison is None:
        return
    page.section("paper", "Paper comparison")
    page.add(f"<p>{esc(comparison.source)} The harness value is the mean over seeds of variant "
             f"<code>{esc(comparison.variant)}</code> (the paper's method); ratio = harness / paper."
             + (" The last columns show the same metric for the other estimators on the same seeds."
                if comparison.rows and comparison.rows[0].beside else "") + "</p>")
    beside = [v for v, _ in comparison.rows[0].beside] if comparison.rows else []
    head = ("<tr><th>case</th><th>condition</th><th>quantity</th><th>harness metric</th><th>paper</th>"
            "<th>harness (mean over seeds)</th><th>ratio</th><th>within factor</th>"
            + "".join(f"<th><code>{esc(v)}</code> (mean over seeds)</th>" for v in beside) + "</tr>")
    rows = []
    for r in comparison.rows:
        unit = f" {r.unit}" if r.unit else ""
        harness = "\u2014" if r.harness is None else fmt_number(r.harness) + unit
        if r.harness is not None and r.harness_std is not None:
            harness += f' <span class="muted">(\u00b1{fmt_number(r.harness_std)} over {r.n} seeds)</span>'
        if r.within_factor is None:
            within = '<span class="muted">not checked</span>'
        elif r.within is None:
            within = "\u2014"
        else:
            cls, word = ("ok", "yes") if r.within else ("bad", "no")
            within = f'<span class="{cls}">{word}</span> (\u00d7{r.within_factor:g})'
        rows.append(f'<tr data-case="{esc(r.case)}" data-metric="{esc(r.metric)}"><td>{esc(r.case)}</td>'
                    f"<td>{esc(r.condition)}</td><td>{esc(r.label)}</td><td><code>{esc(r.metric)}</code></td>"
                    f'<td class="num paper-value">{esc(f"{r.paper:g}" + unit)}</td>'
                    f'<td class="num harness-value">{harness}</td>'
                    f'<td class="num">{esc(fmt_ratio(r.ratio))}</td><td>{within}</td>'
                    + "".join(f'<td class="num beside-value" data-variant="{esc(v)}">'
                              f'{"&mdash;" if x is None else esc(fmt_number(x) + unit)}</td>' for v, x in r.beside)
                    + "</tr>")
    page.add(f'<table id="paper-table">{head}{"".join(rows)}</table>')
    notes = []
    seen = set()
    for r in comparison.rows:
        if r.notes and r.case not in seen:
            seen.add(r.case)
            notes.append(f"<li><b>{esc(r.case)}</b>: {esc(r.notes)}</li>")
    notes += [f"<li>{esc(n)}</li>" for n in comparison.notes]
    if comparison.missing_cases:
        notes.append(f"<li>No harness results for paper case(s) "
                     f"{esc(', '.join(comparison.missing_cases))} with variant {esc(comparison.variant)}.</li>")
    if notes:
        page.add(f'<ul class="paper-notes">{"".join(notes)}</ul>')


def _params_table(results, case, variants):
    keys = order_keys({k for v in variants for k in results.entry(case, v).params})
    if not keys:
        return ""
    rows = []
    for key in keys:
        values = [results.entry(case, v).params.get(key, "\u2014") for v in variants]
        shown = [_param_text(x) for x in values]
        if len(set(shown)) == 1:
            cells = f'<td colspan="{len(variants)}" class="mono">{esc(shown[0])}</td>'
        else:
            cells = "".join(f'<td class="mono">{esc(x)}</td>' for x in shown)
        rows.append(f"<tr><th class=\"mono\">{esc(key)}</th>{cells}</tr>")
    head = "<tr><th>param</th>" + "".join(f"<th>{esc(v)}</th>" for v in variants) + "</tr>"
    return f'<table class="params" data-case="{esc(case)}">{head}{"".join(rows)}</table>'


def order_keys(keys):
    return sorted(keys)


def _param_text(value):
    if isinstance(value, float):
        return fmt_number(value) if value != int(value) or abs(value) >= 1e6 else str(int(value))
    if isinstance(value, (list, dict)):
        import json
        return json.dumps(value, sort_keys=True)
    return str(value)


def metric_tables_section(page, results, tables):
    page.section("metrics", "Metrics per case")
    page.add("<p>Each cell: mean \u00b1 standard deviation over seeds, below it the 95 % confidence "
             "interval of the mean and the number of seeds n. \u2193 lower is better, \u2191 higher is better; "
             "the better variant is <b>bold</b> on a green background (ties are not marked), compared on the "
             "metric's headline (the mean, or the median / max / sum over seeds where the metric registry "
             "says so; that value is then shown too). Rates are fractions in [0, 1] (unit <i>fraction</i>, as in the "
             "metric registry); their interval is Wilson's score interval over the seeds, which stays in [0, 1]; "
             "other intervals are Student-t intervals of the mean.</p>")
    page.add('<div id="metric-tables">')
    for t in tables:
        page.section(f"case-{t.case}", f"case {t.case}", level=3)
        seeds = ", ".join(f"{v}: {t.seeds[v]} seeds" + (f", {t.failed[v]} failed" if t.failed[v] else "")
                          for v in t.variants)
        page.add(f'<p class="muted">{esc(seeds)}</p>')
        page.add(_params_table(results, t.case, t.variants))
        head = ("<tr><th>metric</th><th>unit</th><th>better</th>"
                + "".join(f"<th>{esc(v)}</th>" for v in t.variants) + "</tr>")
        rows = []
        runtime_started = False
        for row in t.rows:
            info = row.info
            if info.runtime and not runtime_started:
                runtime_started = True
                rows.append(f'<tr class="group"><td colspan="{3 + len(t.variants)}">runtime (machine-dependent'
                            f'; {esc(results.context.get("build_type", "?"))} build on '
                            f'{esc(results.context.get("host", "?"))})</td></tr>')
            cells = []
            for cell in row.cells:
                if cell.mean is None:
                    cells.append('<td class="num">\u2014</td>')
                    continue
                main = info.fmt(cell.mean)
                if cell.std is not None:
                    # float noise in the std of identical per-seed values is shown as 0
                    std = 0.0 if cell.std <= 1e-9 * max(1e-12, abs(cell.mean)) else cell.std
                    main += f" \u00b1 {info.fmt(std)}"
                ci = (f"[{info.fmt(cell.ci95[0])}, {info.fmt(cell.ci95[1])}]" if cell.ci95 else "[\u2014]")
                ci += f" n={cell.n}"
                if info.aggregation != "mean" and cell.headline is not None:
                    ci += f"; {info.aggregation} over seeds {info.fmt(cell.headline)}"
                main = f"<b>{esc(main)}</b>" if cell.best else esc(main)
                cls = "num best" if cell.best else "num"
                cells.append(f'<td class="{cls}">{main} <span class="ci">{esc(ci)}</span></td>')
            title = f' title="{esc(info.description)}"' if info.description else ""
            rows.append(f"<tr><td><code{title}>{esc(info.name)}</code></td><td>{esc(info.unit_label())}</td>"
                        f"<td>{esc(info.arrow)}</td>{''.join(cells)}</tr>")
        page.add(f'<table class="metrics" data-case="{esc(t.case)}">{head}{"".join(rows)}</table>')
    page.add("</div>")


def figures_section(page, results, figures):
    if not figures:
        return
    page.section("figures", "Figures")
    by_case = {}
    general = []
    for f in figures:
        (by_case.setdefault(f.case, []) if f.case else general).append(f)
    for f in general:
        _figure(page, f)
    for case in results.case_names:
        if case in by_case:
            page.section(f"figures-{case}", f"case {case}", level=3)
            for f in by_case[case]:
                _figure(page, f)


def _figure(page, f):
    page.add(f'<figure><img src="{esc(f.file)}" alt="{esc(f.title)}">'
             f"<figcaption><b>{esc(f.title)}.</b> {esc(f.caption)}</figcaption></figure>")


def glossary(page, results):
    names = order_metrics(results.metric_names(), results.metrics_info)
    if not names:
        return
    page.section("glossary", "Metric definitions")
    rows = []
    for name in names:
        info = metric_info(name, results.metrics_info)
        better = {"lower": "lower", "higher": "higher", "none": "\u2014"}[info.better]
        rows.append(f"<tr><td><code>{esc(name)}</code></td><td>{esc(info.unit or '')}</td><td>{better}</td>"
                    f"<td>{'yes' if info.runtime else ''}</td><td>{esc(info.description)}</td></tr>")
    page.add("<table><tr><th>metric</th><th>unit</th><th>better</th><th>runtime</th><th>description</th></tr>"
             + "".join(rows) + "</table>")
