//! `cargo run -p embed-example`: prints the embedded render as text.

fn main() {
    match embed_example::render_triangle(16, 8) {
        Ok(texels) => {
            for row in texels.chunks(16) {
                let line: String = row
                    .iter()
                    .map(|c| if c[0] > 0.5 { '#' } else { '.' })
                    .collect();
                println!("{line}");
            }
        }
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
