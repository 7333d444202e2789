//! The interactive page `phase-diagram.html`: one panel per V drawn by the page itself as
//! SVG, with the regions of the mesh as a layer to switch, every point as a marker whose
//! tooltip shows its record, and a click that copies the `peel classify` command that
//! reproduces it.
//!
//! The page is one self-contained file: the data as JSON in a `<script
//! type="application/json">` element, the script and the style sheet inline
//! (`assets/page.js`, `assets/page.css`), no font, image or script from anywhere else, so
//! it works offline and can be mailed. The points are embedded as their `points.jsonl`
//! records, `settings` aside (a sweep's points share them; a point's command carries those
//! that differ from the defaults), so fields a later version adds, such as an `evidence`
//! object, show in the tooltip without a change here: the script renders any nested JSON.

use std::path::Path;

use peel_sweep::{Class, ClassifierSettings, PointResult};
use serde_json::{json, Map, Value};

use super::region_view::class_rgb;
use super::regions::PanelRegions;
use super::symbols::label;
use crate::FigureError;

const SCRIPT: &str = include_str!("../../assets/page.js");
const STYLE: &str = include_str!("../../assets/page.css");

/// The settings of `s` that differ from the defaults, as a JSON object.
fn non_default(s: &ClassifierSettings) -> Map<String, Value> {
    let (Ok(Value::Object(mine)), Ok(Value::Object(defaults))) = (
        serde_json::to_value(s),
        serde_json::to_value(ClassifierSettings::default()),
    ) else {
        return Map::new();
    };
    mine.into_iter()
        .filter(|(k, v)| defaults.get(k) != Some(v))
        .collect()
}

/// The command that classifies `r`'s point again with its settings: `peel classify` with
/// the coordinates as they round-trip, and the settings that differ from the defaults fed
/// through standard input (valid in sh, bash, zsh and fish alike).
pub fn classify_command(r: &PointResult) -> String {
    let point = format!(
        "peel classify -I {} -m {} -V {}",
        r.inertia, r.mass, r.velocity
    );
    let diff = non_default(&r.settings);
    if diff.is_empty() {
        point
    } else {
        // Numbers and field names only: nothing a single-quoted string cannot hold.
        format!(
            "echo '{}' | {point} --settings /dev/stdin",
            Value::Object(diff)
        )
    }
}

/// The record of `r` as the page shows it: every field but `settings`.
fn record(r: &PointResult) -> Value {
    let mut v = serde_json::to_value(r).unwrap_or(Value::Null);
    if let Value::Object(m) = &mut v {
        m.remove("settings");
    }
    v
}

/// The page's data: the classes with their colours, the panels' regions, the points.
fn data(
    title: &str,
    points: &[PointResult],
    regions: Option<&[PanelRegions]>,
    regions_on: bool,
) -> Value {
    let classes: Vec<Value> = Class::ALL
        .iter()
        .map(|&c| {
            let [r, g, b] = class_rgb(c);
            json!({
                "name": c.as_str(),
                "label": label(c),
                "colour": format!("#{r:02x}{g:02x}{b:02x}"),
            })
        })
        .collect();
    json!({
        "title": title,
        "classes": classes,
        "regions": regions.map(|r| serde_json::to_value(r).unwrap_or(Value::Null)),
        "regions_on": regions_on && regions.is_some(),
        "points": points.iter().map(record).collect::<Vec<_>>(),
        "commands": points.iter().map(classify_command).collect::<Vec<_>>(),
    })
}

/// JSON inside a `<script>` element: `</` would end it, so it is escaped (`<\/` is the
/// same string to JSON).
fn script_safe(json: &str) -> String {
    json.replace("</", "<\\/")
}

/// Text inside HTML.
fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The whole page.
pub fn page(
    title: &str,
    points: &[PointResult],
    regions: Option<&[PanelRegions]>,
    regions_on: bool,
) -> String {
    let data = data(title, points, regions, regions_on);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{t}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n\
         <h1>{t}</h1>\n\
         <div id=\"controls\"><label><input type=\"checkbox\" id=\"show-regions\"> regions \
         of the mesh</label> <span id=\"hint\">Hover a point for its record; click it to copy \
         the command that classifies it again.</span></div>\n\
         <div id=\"legend\"></div>\n<div id=\"panels\"></div>\n\
         <div id=\"status\" role=\"status\"></div>\n<div id=\"tooltip\" hidden></div>\n\
         {DATA_OPEN}{d}</script>\n\
         <script>\n{SCRIPT}</script>\n</body>\n</html>\n",
        t = html_escape(title),
        d = script_safe(&data.to_string()),
    )
}

/// The data embedded in a `phase-diagram.html`: `title`, `classes`, `regions`,
/// `points` (the records, `settings` aside) and `commands` (one per point).
pub fn page_data(html: &str) -> Option<Value> {
    let json = html.split(DATA_OPEN).nth(1)?.split("</script>").next()?;
    serde_json::from_str(json).ok()
}

const DATA_OPEN: &str = "<script type=\"application/json\" id=\"data\">";

/// Writes the page to `path`.
pub fn write_page(
    path: &Path,
    title: &str,
    points: &[PointResult],
    regions: Option<&[PanelRegions]>,
    regions_on: bool,
) -> Result<(), FigureError> {
    std::fs::write(path, page(title, points, regions, regions_on))
        .map_err(|e| FigureError::io("write", path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_carry_the_settings_that_differ() {
        let p = peel_model::Params::new(1e-2, 0.1, 4.0).unwrap();
        let why = peel_sweep::ClassifyError::Synthetic { note: "t".into() };
        let mut r = peel_sweep::runner::failed_record(&p, &ClassifierSettings::default(), why);
        assert_eq!(classify_command(&r), "peel classify -I 0.01 -m 0.1 -V 4");
        r.settings.rtol = 1e-7;
        assert_eq!(
            classify_command(&r),
            "echo '{\"rtol\":1e-7}' | peel classify -I 0.01 -m 0.1 -V 4 --settings /dev/stdin"
        );
        assert_eq!(
            script_safe("{\"a\":\"</script>\"}"),
            "{\"a\":\"<\\/script>\"}"
        );
    }
}
