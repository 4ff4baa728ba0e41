//! What the command line writes and prints: the CSV table ([`table`]), the SVG charts ([`chart`], drawn by
//! [`plots`]), the JSON ([`json`]), the summaries' wording ([`text`]), and the files themselves ([`files`]).
pub mod chart;
pub mod files;
pub mod json;
pub mod plots;
pub mod table;
pub mod text;
