//! The text documents of a Monte Carlo folder, as `montecarlo` and `merge` write
//! them: `summary.json` of a campaign or `limit.json` of a failure-boundary search
//! ([`hexadob_study::montecarlo_json`]), and `scenario.toml`, the scenario as run.

use hexadob_sim::{Scenario, SimError};
use hexadob_study::limit::LimitSearch;
use hexadob_study::montecarlo::CampaignSummary;
use hexadob_study::montecarlo_json::{limit_json, summary_json};

/// Why a document cannot be encoded.
#[derive(Debug, thiserror::Error)]
pub enum DocumentError {
    /// `summary.json`.
    #[error("cannot encode the summary")]
    Summary(#[source] serde_json::Error),
    /// `limit.json`.
    #[error("cannot encode limit.json")]
    Limit(#[source] serde_json::Error),
    /// `scenario.toml`.
    #[error("cannot encode the scenario")]
    Scenario(#[source] SimError),
}

/// A folder's JSON document and its `scenario.toml`, by file name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CampaignDocuments {
    /// `summary.json` or `limit.json`.
    pub json_name: &'static str,
    /// Its text.
    pub json: String,
    /// `scenario.toml`'s text.
    pub scenario_toml: String,
}

impl CampaignDocuments {
    /// (file name, text) of each document, the JSON first.
    pub fn files(&self) -> [(&str, &str); 2] {
        [
            (self.json_name, &self.json),
            ("scenario.toml", &self.scenario_toml),
        ]
    }
}

/// `scenario` as `scenario.toml`.
pub fn scenario_toml(scenario: &Scenario) -> Result<String, DocumentError> {
    scenario.to_toml_string().map_err(DocumentError::Scenario)
}

/// `summary.json` of a campaign of the scenario named `scenario_name` with the
/// dispersed `columns`, beside `scenario_toml` (the scenario's text as run).
pub fn summary_documents(
    summary: &CampaignSummary,
    scenario_name: &str,
    columns: &[String],
    scenario_toml: String,
) -> Result<CampaignDocuments, DocumentError> {
    Ok(CampaignDocuments {
        json_name: "summary.json",
        json: summary_json(summary, scenario_name, columns).map_err(DocumentError::Summary)?,
        scenario_toml,
    })
}

/// `limit.json` of a search on the scenario named `scenario_name`, beside the
/// scenario as run.
pub fn limit_documents(
    search: &LimitSearch,
    scenario_name: &str,
    scenario: &Scenario,
) -> Result<CampaignDocuments, DocumentError> {
    Ok(CampaignDocuments {
        json_name: "limit.json",
        json: limit_json(search, scenario_name).map_err(DocumentError::Limit)?,
        scenario_toml: scenario_toml(scenario)?,
    })
}
