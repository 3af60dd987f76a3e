//! Native and web entry points of the H4 simulator.

#![cfg_attr(not(debug_assertions), windows_subsystem = "windows")] // no console on Windows

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    env_logger::init(); // RUST_LOG=info for logs.
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("H4 simulator")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([640.0, 400.0]),
        renderer: eframe::Renderer::Wgpu,
        depth_buffer: h4_sim::view3d::EGUI_DEPTH_BITS,
        ..Default::default()
    };
    eframe::run_native(
        "h4-sim",
        options,
        Box::new(|cc| Ok(Box::new(h4_sim::H4App::new(cc)))),
    )
}

#[cfg(target_arch = "wasm32")]
fn main() {
    use wasm_bindgen::JsCast as _;

    eframe::WebLogger::init(log::LevelFilter::Info).ok();
    let runner = eframe::WebRunner::new();
    // WebRunner installed its panic hook; chain one that tells the user on the page.
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        previous(info);
        show_page_message(&format!(
            "The simulator crashed and has stopped. Reload the page to start again.\n\n{info}"
        ));
    }));

    wasm_bindgen_futures::spawn_local(async move {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            log::error!("no document");
            return;
        };
        let Some(canvas) = document
            .get_element_by_id("the_canvas_id")
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            show_page_message("The page has no canvas with id the_canvas_id.");
            return;
        };
        let started = runner
            .start(
                canvas,
                eframe::WebOptions {
                    depth_buffer: h4_sim::view3d::EGUI_DEPTH_BITS,
                    ..Default::default()
                },
                Box::new(|cc| Ok(Box::new(h4_sim::H4App::new(cc)))),
            )
            .await;
        match started {
            Ok(()) => {
                // Hidden, not removed: the panic hook reuses it for its message.
                if let Some(loading) = document.get_element_by_id("loading_text") {
                    let _ = loading.set_attribute("style", "display: none");
                }
            }
            Err(err) => {
                log::error!("failed to start eframe: {err:?}");
                show_page_message(&format!(
                    "The simulator could not start (no WebGPU or WebGL2?).\n\n{err:?}"
                ));
            }
        }
    });
}

/// Replaces the loading text with a message, visible over the canvas.
#[cfg(target_arch = "wasm32")]
fn show_page_message(text: &str) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Some(el) = document.get_element_by_id("loading_text") else {
        return;
    };
    el.set_text_content(Some(text));
    let _ = el.set_attribute("class", "centered message");
    let _ = el.set_attribute("style", "display: block");
}
