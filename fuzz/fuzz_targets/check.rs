//! Whole front end on arbitrary text: parse, resolve stdlib imports, check,
//! render diagnostics (human and JSON), and format. Formatting must be
//! idempotent and its output must parse without errors.

#![no_main]

use lgnc::diag::{render_human, render_json, RenderStyle, Sink};
use lgnc::source::SourceMap;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data).into_owned();

    let c = lgnc::compile_text("<fuzz>", text.clone(), None);
    let _ = render_human(&c.diagnostics, &c.sources, RenderStyle::Plain);
    let _ = render_json(&c.diagnostics, &c.sources);

    if let Ok(once) = lgnc::fmt::format_source("<fuzz>", &text) {
        // The formatted text parses without errors...
        let mut map = SourceMap::new();
        let file = map.add("<formatted>", None, once.clone());
        let mut sink = Sink::new();
        let _ = lgnc::syntax::parse(file, &once, &mut sink);
        if sink.has_errors() {
            panic!(
                "formatted output does not parse\n--- input ---\n{text}\n--- formatted ---\n{once}\n--- errors ---\n{}",
                render_human(&sink.into_sorted(), &map, RenderStyle::Plain)
            );
        }
        // ...and formatting it again changes nothing.
        match lgnc::fmt::format_source("<formatted>", &once) {
            Ok(twice) => {
                if twice != once {
                    panic!("formatting is not idempotent\n--- input ---\n{text}\n--- once ---\n{once}\n--- twice ---\n{twice}");
                }
            }
            Err(e) => panic!(
                "formatted output does not format\n--- formatted ---\n{once}\n--- errors ---\n{e}"
            ),
        }
    }
});
