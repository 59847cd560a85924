//! The coverage model: [`Bin`]s with goals, [`Coverpoint`]s, [`Cross`]es
//! of two points (with [`Ignore`]d pairs), [`Covergroup`]s and the
//! [`Model`], their builders, [`Model::validate`], and the first difference
//! between two models (what a failed merge reports).

use std::collections::BTreeSet;

use super::ModelError;

/// One bin of a coverpoint.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Bin {
    /// The bin's name, unique within its point.
    pub name: String,
    /// How many hits close the bin; 0 makes it informational (counted and
    /// reported, never a hole, not part of closure).
    pub goal: u64,
}

/// A coverpoint: one sampled quantity and its bins.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Coverpoint {
    /// The point's name, unique among the points and crosses of its group.
    pub name: String,
    /// The bins, in report order.
    pub bins: Vec<Bin>,
}

impl Coverpoint {
    /// A point with no bins yet.
    pub fn new(name: impl Into<String>) -> Self {
        Coverpoint {
            name: name.into(),
            bins: Vec::new(),
        }
    }

    /// Adds one bin.
    pub fn bin(mut self, name: impl Into<String>, goal: u64) -> Self {
        self.bins.push(Bin {
            name: name.into(),
            goal,
        });
        self
    }

    /// Adds one bin per name, all with the same goal.
    pub fn bins<I, S>(mut self, names: I, goal: u64) -> Self
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        self.bins.extend(names.into_iter().map(|n| Bin {
            name: n.into(),
            goal,
        }));
        self
    }

    /// The index of bin `name`, if the point has it.
    pub fn bin_index(&self, name: &str) -> Option<usize> {
        self.bins.iter().position(|b| b.name == name)
    }
}

/// A pair of bins a cross leaves out: an unreachable or illegal combination.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Ignore {
    /// The bin of the cross's first point ([`Cross::a`]).
    pub a: String,
    /// The bin of the cross's second point ([`Cross::b`]).
    pub b: String,
    /// Why the pair is left out (shown in the report).
    pub reason: String,
}

/// The cross of two coverpoints of one group: every pair `(bin of a, bin
/// of b)` is a cross bin with [`goal`](Cross::goal), except the pairs in
/// [`ignore`](Cross::ignore).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cross {
    /// The cross's name, unique among the points and crosses of its group.
    pub name: String,
    /// The first point (the rows of its grid).
    pub a: String,
    /// The second point (the columns of its grid).
    pub b: String,
    /// The goal of every cross bin that is not ignored; 0 makes the cross
    /// informational.
    pub goal: u64,
    /// The pairs left out, with their reasons.
    pub ignore: Vec<Ignore>,
}

impl Cross {
    /// The cross `name` of points `a` and `b`, every pair with `goal`.
    pub fn new(
        name: impl Into<String>,
        a: impl Into<String>,
        b: impl Into<String>,
        goal: u64,
    ) -> Self {
        Cross {
            name: name.into(),
            a: a.into(),
            b: b.into(),
            goal,
            ignore: Vec::new(),
        }
    }

    /// Leaves out the pair (`a_bin`, `b_bin`), for `reason`.
    pub fn ignore(
        mut self,
        a_bin: impl Into<String>,
        b_bin: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        self.ignore.push(Ignore {
            a: a_bin.into(),
            b: b_bin.into(),
            reason: reason.into(),
        });
        self
    }

    /// Whether the pair (`a_bin`, `b_bin`) is ignored.
    pub fn ignores(&self, a_bin: &str, b_bin: &str) -> bool {
        self.ignore.iter().any(|i| i.a == a_bin && i.b == b_bin)
    }
}

/// A covergroup: points sampled together, and crosses of them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Covergroup {
    /// The group's name, unique in its model.
    pub name: String,
    /// The coverpoints, in report order.
    pub points: Vec<Coverpoint>,
    /// The crosses, in report order.
    pub crosses: Vec<Cross>,
}

impl Covergroup {
    /// A group with no points yet.
    pub fn new(name: impl Into<String>) -> Self {
        Covergroup {
            name: name.into(),
            points: Vec::new(),
            crosses: Vec::new(),
        }
    }

    /// Adds a coverpoint.
    pub fn point(mut self, point: Coverpoint) -> Self {
        self.points.push(point);
        self
    }

    /// Adds a cross.
    pub fn cross(mut self, cross: Cross) -> Self {
        self.crosses.push(cross);
        self
    }

    /// The point called `name`, if any.
    pub fn point_named(&self, name: &str) -> Option<&Coverpoint> {
        self.points.iter().find(|p| p.name == name)
    }

    /// The cross called `name`, if any.
    pub fn cross_named(&self, name: &str) -> Option<&Cross> {
        self.crosses.iter().find(|c| c.name == name)
    }
}

/// A coverage model: named covergroups.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Model {
    /// The model's name (shown in reports).
    pub name: String,
    /// The groups, in report order.
    pub groups: Vec<Covergroup>,
}

impl Model {
    /// A model with no groups yet.
    pub fn new(name: impl Into<String>) -> Self {
        Model {
            name: name.into(),
            groups: Vec::new(),
        }
    }

    /// Adds a group.
    pub fn group(mut self, group: Covergroup) -> Self {
        self.groups.push(group);
        self
    }

    /// The group called `name`, if any.
    pub fn group_named(&self, name: &str) -> Option<&Covergroup> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// Checks that the model is consistent: no empty names; group names
    /// unique; within a group, point and cross names unique together; every
    /// point has bins, with unique names; every cross names two different
    /// points of its group; every ignored pair names a bin of each point,
    /// and no pair is ignored twice. Returns the first problem in model
    /// order.
    pub fn validate(&self) -> Result<(), ModelError> {
        let empty = |what: String| Err(ModelError::EmptyName { what });
        if self.name.is_empty() {
            return empty("the model".into());
        }
        let mut groups = BTreeSet::new();
        for g in &self.groups {
            if g.name.is_empty() {
                return empty(format!("a group of model `{}`", self.name));
            }
            if !groups.insert(g.name.as_str()) {
                return Err(ModelError::DuplicateGroup {
                    group: g.name.clone(),
                });
            }
            validate_group(g)?;
        }
        Ok(())
    }
}

/// [`Model::validate`] for one group.
fn validate_group(g: &Covergroup) -> Result<(), ModelError> {
    let group = || g.name.clone();
    let mut items = BTreeSet::new();
    for p in &g.points {
        if p.name.is_empty() {
            return Err(ModelError::EmptyName {
                what: format!("a point of group `{}`", g.name),
            });
        }
        if !items.insert(p.name.as_str()) {
            return Err(ModelError::DuplicateItem {
                group: group(),
                name: p.name.clone(),
            });
        }
        if p.bins.is_empty() {
            return Err(ModelError::NoBins {
                group: group(),
                point: p.name.clone(),
            });
        }
        let mut bins = BTreeSet::new();
        for b in &p.bins {
            if b.name.is_empty() {
                return Err(ModelError::EmptyName {
                    what: format!("a bin of point `{}` of group `{}`", p.name, g.name),
                });
            }
            if !bins.insert(b.name.as_str()) {
                return Err(ModelError::DuplicateBin {
                    group: group(),
                    point: p.name.clone(),
                    bin: b.name.clone(),
                });
            }
        }
    }
    for c in &g.crosses {
        if c.name.is_empty() {
            return Err(ModelError::EmptyName {
                what: format!("a cross of group `{}`", g.name),
            });
        }
        if !items.insert(c.name.as_str()) {
            return Err(ModelError::DuplicateItem {
                group: group(),
                name: c.name.clone(),
            });
        }
        let point = |name: &str| {
            g.point_named(name)
                .ok_or_else(|| ModelError::UnknownCrossPoint {
                    group: group(),
                    cross: c.name.clone(),
                    point: name.to_string(),
                })
        };
        let (a, b) = (point(&c.a)?, point(&c.b)?);
        if c.a == c.b {
            return Err(ModelError::SelfCross {
                group: group(),
                cross: c.name.clone(),
                point: c.a.clone(),
            });
        }
        let mut pairs = BTreeSet::new();
        for i in &c.ignore {
            for (p, bin) in [(a, &i.a), (b, &i.b)] {
                if p.bin_index(bin).is_none() {
                    return Err(ModelError::UnknownIgnoreBin {
                        group: group(),
                        cross: c.name.clone(),
                        point: p.name.clone(),
                        bin: bin.clone(),
                    });
                }
            }
            if !pairs.insert((i.a.as_str(), i.b.as_str())) {
                return Err(ModelError::DuplicateIgnore {
                    group: group(),
                    cross: c.name.clone(),
                    a: i.a.clone(),
                    b: i.b.clone(),
                });
            }
        }
    }
    Ok(())
}

/// The first difference between two models, in model order, as text (e.g.
/// "group `g`, point `p`, bin `7`: goal 20 vs 40"); `None` if they are
/// equal.
pub(super) fn first_difference(x: &Model, y: &Model) -> Option<String> {
    if x.name != y.name {
        return Some(format!("model name `{}` vs `{}`", x.name, y.name));
    }
    for (gx, gy) in x.groups.iter().zip(&y.groups) {
        if let Some(d) = group_difference(gx, gy) {
            return Some(d);
        }
    }
    if x.groups.len() != y.groups.len() {
        return Some(format!("{} groups vs {}", x.groups.len(), y.groups.len()));
    }
    None
}

/// [`first_difference`] of two groups at the same position.
fn group_difference(x: &Covergroup, y: &Covergroup) -> Option<String> {
    if x.name != y.name {
        return Some(format!("group `{}` vs `{}`", x.name, y.name));
    }
    let at = format!("group `{}`", x.name);
    for (px, py) in x.points.iter().zip(&y.points) {
        if px.name != py.name {
            return Some(format!("{at}: point `{}` vs `{}`", px.name, py.name));
        }
        let at = format!("{at}, point `{}`", px.name);
        for (bx, by) in px.bins.iter().zip(&py.bins) {
            if bx.name != by.name {
                return Some(format!("{at}: bin `{}` vs `{}`", bx.name, by.name));
            }
            if bx.goal != by.goal {
                return Some(format!(
                    "{at}, bin `{}`: goal {} vs {}",
                    bx.name, bx.goal, by.goal
                ));
            }
        }
        if px.bins.len() != py.bins.len() {
            return Some(format!("{at}: {} bins vs {}", px.bins.len(), py.bins.len()));
        }
    }
    if x.points.len() != y.points.len() {
        return Some(format!(
            "{at}: {} points vs {}",
            x.points.len(),
            y.points.len()
        ));
    }
    for (cx, cy) in x.crosses.iter().zip(&y.crosses) {
        if cx.name != cy.name {
            return Some(format!("{at}: cross `{}` vs `{}`", cx.name, cy.name));
        }
        let at = format!("{at}, cross `{}`", cx.name);
        if (&cx.a, &cx.b) != (&cy.a, &cy.b) {
            return Some(format!(
                "{at}: points {} x {} vs {} x {}",
                cx.a, cx.b, cy.a, cy.b
            ));
        }
        if cx.goal != cy.goal {
            return Some(format!("{at}: goal {} vs {}", cx.goal, cy.goal));
        }
        if cx.ignore != cy.ignore {
            return Some(format!("{at}: different ignored pairs"));
        }
    }
    if x.crosses.len() != y.crosses.len() {
        return Some(format!(
            "{at}: {} crosses vs {}",
            x.crosses.len(),
            y.crosses.len()
        ));
    }
    None
}
