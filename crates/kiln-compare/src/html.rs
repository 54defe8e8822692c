//! `index.html`: the frames with a wipe slider between the reference and each graph, the
//! error maps and the table. Everything is in the file or beside it: it works offline.

use crate::report::Comparison;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub fn index_html(c: &Comparison, reference_image: &str, table_markdown: &str) -> String {
    let mut body = String::new();
    for g in &c.graphs {
        let Some(error) = &g.error else { continue };
        let name = escape(&g.name);
        body.push_str(&format!(
            r#"<section><h2>{name} against {reference}</h2>
<p>FLIP mean {flip:.4}, PSNR {psnr}, max {steps} steps</p>
<div class="wipe" style="aspect-ratio:{w}/{h}">
  <img src="{frame}" alt="{name}">
  <img class="top" src="{reference_image}" alt="reference">
  <input type="range" min="0" max="100" value="50" aria-label="wipe between the reference and {name}">
</div>
<p class="maps">{maps}</p></section>
"#,
            reference = escape(&c.reference),
            flip = error.flip.mean,
            psnr = error.psnr_db.map_or("∞ dB".into(), |p| format!("{p:.2} dB")),
            steps = error.max_steps,
            w = c.width,
            h = c.height,
            frame = escape(&g.images.frame),
            maps = [("FLIP error", &g.images.flip), ("|difference|", &g.images.difference)]
                .iter()
                .filter_map(|(t, p)| p.as_ref().map(|p| format!(
                    r#"<figure><img src="{}" alt="{t}"><figcaption>{t}</figcaption></figure>"#,
                    escape(p)
                )))
                .collect::<String>(),
        ));
    }
    format!(
        r#"<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>Comparison on {scene}</title>
<style>
body {{ font: 14px sans-serif; background: #1b1b1b; color: #ddd; margin: 2em; }}
.wipe {{ position: relative; max-width: 100%; width: {w}px; }}
.wipe img {{ position: absolute; inset: 0; width: 100%; height: 100%; image-rendering: pixelated; }}
.wipe img.top {{ clip-path: inset(0 50% 0 0); }}
.wipe input {{ position: absolute; left: 0; right: 0; bottom: -2em; width: 100%; }}
.maps {{ display: flex; gap: 1em; margin-top: 3em; }}
.maps img {{ max-width: 45vw; }}
pre {{ white-space: pre-wrap; }}
</style></head><body>
<h1>Comparison on {scene}</h1>
<p>The left of each slider shows {reference}, the right the graph.</p>
{body}
<h2>Tables</h2><pre>{table}</pre>
<script>
for (const wipe of document.querySelectorAll('.wipe')) {{
  const top = wipe.querySelector('img.top');
  const slider = wipe.querySelector('input');
  const follow = () => {{ top.style.clipPath = `inset(0 ${{100 - slider.value}}% 0 0)`; }};
  slider.addEventListener('input', follow);
  follow();
}}
</script></body></html>
"#,
        scene = escape(&c.scene),
        reference = escape(&c.reference),
        w = c.width,
        table = escape(table_markdown),
    )
}
