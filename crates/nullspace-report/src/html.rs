//! `report.html`: one self-contained page with the summary table, the 3D replay, the figures
//! and the scenario.

use base64::Engine;

use crate::{Figure, ReportInput};

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The report page. Figures are inlined as base64 SVG images; a small script reports on load
/// how many images decoded (`data-loaded` / `data-images` on `<body>`), for browser tests.
/// The 3D replay (three.js, inlined) follows the summary table; `report.html#replay&t=12`
/// opens it full-window at t = 12 s.
pub fn html(input: &ReportInput<'_>, figures: &[Figure]) -> String {
    let mut page = String::new();
    page.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    page.push_str(&format!("<title>{}</title>\n", escape(&input.title)));
    page.push_str("<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}td:first-child,th:first-child{text-align:left}figure{margin:1.5em 0}img{max-width:100%;border:1px solid #eee}pre{background:#f6f6f6;padding:1em;overflow-x:auto;font-size:85%}");
    page.push_str(crate::replay::STYLE);
    page.push_str("</style>\n");
    page.push_str("</head>\n<body data-images=\"0\" data-loaded=\"0\">\n");
    page.push_str(&format!("<h1>{}</h1>\n", escape(&input.title)));
    page.push_str("<p id=\"image-status\">figures loading…</p>\n<h2>Summary</h2>\n<table>\n<tr>");
    for cell in &input.table.0 {
        page.push_str(&format!("<th>{}</th>", escape(cell)));
    }
    page.push_str("</tr>\n");
    for row in &input.table.1 {
        page.push_str("<tr>");
        for cell in row {
            page.push_str(&format!("<td>{}</td>", escape(cell)));
        }
        page.push_str("</tr>\n");
    }
    page.push_str("</table>\n");
    page.push_str(&crate::replay::section(input));
    page.push_str("<h2>Figures</h2>\n");
    let engine = base64::engine::general_purpose::STANDARD;
    let embed = |page: &mut String, figure: &Figure| {
        page.push_str(&format!(
            "<figure id=\"{name}\"><img alt=\"{title}\" src=\"data:image/svg+xml;base64,{data}\"><figcaption>{title} (<code>{name}.svg</code>, <code>{name}.png</code>)</figcaption></figure>\n",
            name = escape(&figure.name),
            title = escape(&figure.title),
            data = engine.encode(figure.svg.as_bytes())
        ));
    };
    for figure in figures.iter().filter(|f| f.task.is_none()) {
        embed(&mut page, figure);
    }
    // A stack's tasks, one error figure each, in priority order.
    let mut tasks = figures.iter().filter(|f| f.task.is_some()).peekable();
    if tasks.peek().is_some() {
        page.push_str("<h2>Tasks</h2>\n");
        for figure in tasks {
            embed(&mut page, figure);
        }
    }
    page.push_str(&format!(
        "<h2>Scenario</h2>\n<pre>{}</pre>\n",
        escape(&input.scenario)
    ));
    page.push_str("<script>\nwindow.addEventListener('load', function () {\n  var images = Array.prototype.slice.call(document.images);\n  var loaded = images.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;\n  document.body.setAttribute('data-images', images.length);\n  document.body.setAttribute('data-loaded', loaded);\n  document.getElementById('image-status').textContent = loaded + ' of ' + images.length + ' figures loaded';\n});\n</script>\n</body>\n</html>\n");
    page
}
