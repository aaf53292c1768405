//! grainflow: event-driven simulation of inelastic hard disks and spheres, replicating
//! A. Mahajan, "Two Problems on Driven Granular Matter: Poiseuille and Taylor-Couette Flows"
//! (JNCASR 2016) figure by figure, with a verdict per published claim.
//!
//! Layers point one way: [`engine`] -> [`observe`] -> [`scenes`] -> [`analysis`] -> [`plot`]
//! -> [`pipeline`] -> [`thesis`] -> [`registry`] -> [`cli`] and [`report`].

pub mod analysis;
pub mod cli;
pub mod engine;
pub mod fsutil;
pub mod observe;
pub mod pipeline;
pub mod plot;
pub mod registry;
pub mod report;
pub mod scenes;
pub mod theory;
pub mod thesis;
