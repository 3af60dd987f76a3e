//! Copying a scenario link to the clipboard, and learning whether it worked.
//!
//! In the browser the clipboard answers asynchronously and may refuse (no secure context, no
//! permission, a headless browser), so a copy returns a [`PendingCopy`] the app polls each frame.
//! Natively (built without eframe's clipboard feature) nothing is copied and the app says so.

use std::cell::RefCell;
use std::rc::Rc;

/// How a copy ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CopyOutcome {
    // Only the browser build can copy.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    Copied,
    /// Why the text is not on the clipboard.
    Failed(String),
}

/// A copy in flight: the outcome appears once the clipboard answers.
#[derive(Clone, Debug, Default)]
pub struct PendingCopy(Rc<RefCell<Option<CopyOutcome>>>);

impl PendingCopy {
    fn done(outcome: CopyOutcome) -> Self {
        Self(Rc::new(RefCell::new(Some(outcome))))
    }

    /// The outcome, once known (returned once).
    pub fn take(&self) -> Option<CopyOutcome> {
        self.0.borrow_mut().take()
    }
}

/// Starts copying `text`; `ctx` is repainted when the clipboard answers.
#[cfg(target_arch = "wasm32")]
pub fn copy(ctx: &egui::Context, text: &str) -> PendingCopy {
    let Some(window) = web_sys::window() else {
        return PendingCopy::done(CopyOutcome::Failed("no browser window".to_owned()));
    };
    // `navigator.clipboard` is undefined outside a secure context (e.g. plain http on a LAN).
    if !window.is_secure_context() {
        return PendingCopy::done(CopyOutcome::Failed(
            "the page is not in a secure context (https or localhost)".to_owned(),
        ));
    }
    let promise = window.navigator().clipboard().write_text(text);
    let pending = PendingCopy::default();
    let slot = pending.clone();
    let ctx = ctx.clone();
    wasm_bindgen_futures::spawn_local(async move {
        let outcome = match wasm_bindgen_futures::JsFuture::from(promise).await {
            Ok(_) => CopyOutcome::Copied,
            Err(e) => CopyOutcome::Failed(
                e.as_string()
                    .or_else(|| {
                        js_sys::Reflect::get(&e, &"message".into())
                            .ok()
                            .and_then(|m| m.as_string())
                    })
                    .unwrap_or_else(|| "the browser refused".to_owned()),
            ),
        };
        *slot.0.borrow_mut() = Some(outcome);
        ctx.request_repaint();
    });
    pending
}

#[cfg(not(target_arch = "wasm32"))]
pub fn copy(_ctx: &egui::Context, _text: &str) -> PendingCopy {
    PendingCopy::done(CopyOutcome::Failed(
        "this build has no clipboard support".to_owned(),
    ))
}
