use lgnc::diag::{render_human, RenderStyle, Sink};
use lgnc::source::SourceMap;

#[test]
fn smoke() {
    let path = std::env::var("LGN").unwrap_or("stdlib/layouts.lgn".into());
    let text = std::fs::read_to_string(&path).unwrap();
    let mut map = SourceMap::new();
    let id = map.add(path.clone(), None, text.clone());
    let mut sink = Sink::new();
    let f = lgnc::syntax::parse(id, &text, &mut sink);
    println!("{:#?}", f.items.len());
    println!("{}", render_human(sink.diagnostics(), &map, RenderStyle::Plain));
    if std::env::var("DUMP").is_ok() { println!("{:#?}", f); }
}
