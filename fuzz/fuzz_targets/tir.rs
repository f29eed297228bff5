//! MSC Adams property-file readers on arbitrary text: `read_tyre` and
//! `read_road` must never panic, and the diagnostics they report must render.

#![no_main]

use lgnc::diag::{render_human, render_json, RenderStyle, Sink};
use lgnc::source::SourceMap;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data).into_owned();
    let mut map = SourceMap::new();
    let file = map.add("<fuzz>", None, text.clone());

    let mut sink = Sink::new();
    let _ = lgnc::adams::read_tyre(file, &text, &mut sink);
    let _ = lgnc::adams::read_road(file, &text, &mut sink);

    let diags = sink.into_sorted();
    let _ = render_human(&diags, &map, RenderStyle::Plain);
    let _ = render_json(&diags, &map);
});
