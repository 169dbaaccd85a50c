//! Euler elasticae (placeholder while being written).
#![allow(missing_docs)]
use crate::{Error, Pose};
pub struct Elastica;
impl Elastica { pub fn end(&self) -> Pose { Pose::new(0.0, 0.0, 0.0) } }
pub struct ElasticaSolution;
impl ElasticaSolution { pub fn optima(&self) -> &[Elastica] { &[] } }
pub fn solve(_q: Pose, _l: f64) -> Result<ElasticaSolution, Error> { Err(Error::NotFound { x: 0.0, y: 0.0, theta: 0.0 }) }
