//! Saving the last run (CSV) and the parameters (JSON): a download in the browser, a file in
//! the working directory natively.

use h4_core::StepRecord;

use crate::error::ExportError;
use crate::runner::params_and_config;
use crate::settings::Settings;

/// Significant digits of the numbers in the run CSV: finer than the model's accuracy, short
/// enough to read.
const CSV_DIGITS: usize = 6;

/// CSV of the recorded steps, with the core's header: one row per `interval_s` of simulated
/// time (the records are 1 ms apart, so a shorter interval keeps them all).
pub fn run_csv(records: &[StepRecord], interval_s: f64) -> String {
    let mut out = String::with_capacity(64 + records.len().min(100_000) * 240);
    out.push_str(StepRecord::CSV_HEADER);
    out.push('\n');
    let mut next_t_s = f64::NEG_INFINITY;
    for r in records {
        if r.t_s < next_t_s {
            continue;
        }
        // A little slack, so rows 1 ms apart are not skipped for rounding.
        next_t_s = r.t_s + interval_s * 0.999;
        out.push_str(&r.csv_row_readable(CSV_DIGITS));
        out.push('\n');
    }
    out
}

/// JSON of the robot parameters and simulator configuration in use, plus the app settings.
pub fn params_json(s: &Settings) -> Result<String, ExportError> {
    let (params, config) = params_and_config(s);
    let doc = serde_json::json!({
        "params": params,
        "config": config,
        "settings": s,
    });
    Ok(serde_json::to_string_pretty(&doc)?)
}

/// Offers `contents` to the user under `file_name`. Returns what happened, for a notice.
pub fn save(file_name: &str, mime: &str, contents: &str) -> Result<String, ExportError> {
    save_impl(file_name, mime, contents)
}

#[cfg(not(target_arch = "wasm32"))]
fn save_impl(file_name: &str, _mime: &str, contents: &str) -> Result<String, ExportError> {
    let write_error = |path: &std::path::Path| {
        let path = path.display().to_string();
        move |source| ExportError::Write { path, source }
    };
    let dir = std::env::current_dir().map_err(write_error(std::path::Path::new(".")))?;
    let path = dir.join(file_name);
    std::fs::write(&path, contents).map_err(write_error(&path))?;
    Ok(format!("Saved {}", path.display()))
}

#[cfg(target_arch = "wasm32")]
fn save_impl(file_name: &str, mime: &str, contents: &str) -> Result<String, ExportError> {
    use wasm_bindgen::JsCast as _;
    let js_err = |e: wasm_bindgen::JsValue| ExportError::Browser(format!("{e:?}"));
    let parts = js_sys::Array::of1(&wasm_bindgen::JsValue::from_str(contents));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob =
        web_sys::Blob::new_with_str_sequence_and_options(&parts, &options).map_err(js_err)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js_err)?;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| ExportError::Browser("the page has no document".to_owned()))?;
    let anchor = document
        .create_element("a")
        .map_err(js_err)?
        .dyn_into::<web_sys::HtmlAnchorElement>()
        .map_err(|_| ExportError::Browser("no download link could be made".to_owned()))?;
    anchor.set_href(&url);
    anchor.set_download(file_name);
    anchor.click();
    web_sys::Url::revoke_object_url(&url).map_err(js_err)?;
    Ok(format!("Downloaded {file_name}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_json_holds_gains_and_settings() {
        let Ok(json) = params_json(&Settings::default()) else {
            panic!("serialisable");
        };
        assert!(
            json.contains("kp_per_s") && json.contains("cycle_time_s"),
            "{json}"
        );
    }

    #[test]
    fn csv_has_header_and_one_row_per_interval() {
        let csv = run_csv(&[], 1e-3);
        assert_eq!(csv.lines().count(), 1);
        assert!(csv.starts_with("t_s,"));
        let mut runner = crate::runner::Runner::default();
        let settings = Settings::default();
        runner.rebuild(&settings, None);
        runner.single_step(&settings);
        let records = runner.records();
        assert!(records.len() >= 9, "{} records in 10 ms", records.len());
        let every_ms = run_csv(records, 1e-3);
        assert_eq!(every_ms.lines().count(), 1 + records.len());
        let every_5_ms = run_csv(records, 5e-3);
        assert_eq!(every_5_ms.lines().count(), 1 + records.len().div_ceil(5));
        // Six significant digits: the first motor angle, not 0.9703000000e0-style noise.
        let row = every_ms.lines().nth(1).unwrap_or_default();
        let theta1 = row.split(',').nth(1).unwrap_or_default();
        assert!(theta1.len() <= 9, "{row}");
    }
}
