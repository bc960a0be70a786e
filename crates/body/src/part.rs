//! The 14 rigid parts of the body model and the kinematic tree that joins them.

/// Which side of the body a part belongs to (the subject's own left and right).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// On the body's midline: torso, neck, head.
    Centre,
    /// The subject's left.
    Left,
    /// The subject's right.
    Right,
}

/// The class of limb a part belongs to; the PEF weighs boundary against region per class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LimbClass {
    /// Torso, neck and head.
    Trunk,
    /// Upper arms and forearms.
    Arm,
    /// Thighs, shanks and feet.
    Leg,
}

/// One of the 14 rigid parts (method.md §2), listed in topological order of the kinematic
/// tree: every part comes after its parent, and the root, the lower torso, comes first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Part {
    /// Pelvis to waist; the root of the tree, its origin is the pelvis centre.
    LowerTorso,
    /// Waist to shoulders.
    UpperTorso,
    /// Shoulders to the base of the head.
    Neck,
    /// A sphere above the neck.
    Head,
    /// Left thigh, hip to knee.
    ThighL,
    /// Left shank, knee to ankle.
    ShankL,
    /// Left foot, heel to toe.
    FootL,
    /// Right thigh.
    ThighR,
    /// Right shank.
    ShankR,
    /// Right foot.
    FootR,
    /// Left upper arm, shoulder to elbow.
    UpperArmL,
    /// Left forearm, elbow to wrist.
    ForearmL,
    /// Right upper arm.
    UpperArmR,
    /// Right forearm.
    ForearmR,
}

/// Number of parts in the model.
pub const PART_COUNT: usize = 14;

impl Part {
    /// All parts in topological order (parents before children).
    pub const ALL: [Part; PART_COUNT] = [
        Part::LowerTorso,
        Part::UpperTorso,
        Part::Neck,
        Part::Head,
        Part::ThighL,
        Part::ShankL,
        Part::FootL,
        Part::ThighR,
        Part::ShankR,
        Part::FootR,
        Part::UpperArmL,
        Part::ForearmL,
        Part::UpperArmR,
        Part::ForearmR,
    ];

    /// Position of the part in [`Part::ALL`]; its label in a label image is `index + 1`.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The part with a given index, if any.
    pub fn from_index(index: usize) -> Option<Part> {
        Part::ALL.get(index).copied()
    }

    /// The part's name, as the Python API and the label legend give it.
    pub const fn name(self) -> &'static str {
        match self {
            Part::LowerTorso => "lower_torso",
            Part::UpperTorso => "upper_torso",
            Part::Neck => "neck",
            Part::Head => "head",
            Part::ThighL => "thigh_l",
            Part::ShankL => "shank_l",
            Part::FootL => "foot_l",
            Part::ThighR => "thigh_r",
            Part::ShankR => "shank_r",
            Part::FootR => "foot_r",
            Part::UpperArmL => "upper_arm_l",
            Part::ForearmL => "forearm_l",
            Part::UpperArmR => "upper_arm_r",
            Part::ForearmR => "forearm_r",
        }
    }

    /// The part it hangs from in the kinematic tree; `None` for the root.
    pub const fn parent(self) -> Option<Part> {
        match self {
            Part::LowerTorso => None,
            Part::UpperTorso => Some(Part::LowerTorso),
            Part::Neck => Some(Part::UpperTorso),
            Part::Head => Some(Part::Neck),
            Part::ThighL | Part::ThighR => Some(Part::LowerTorso),
            Part::ShankL => Some(Part::ThighL),
            Part::ShankR => Some(Part::ThighR),
            Part::FootL => Some(Part::ShankL),
            Part::FootR => Some(Part::ShankR),
            Part::UpperArmL | Part::UpperArmR => Some(Part::UpperTorso),
            Part::ForearmL => Some(Part::UpperArmL),
            Part::ForearmR => Some(Part::UpperArmR),
        }
    }

    /// The subject's side the part is on.
    pub const fn side(self) -> Side {
        match self {
            Part::LowerTorso | Part::UpperTorso | Part::Neck | Part::Head => Side::Centre,
            Part::ThighL | Part::ShankL | Part::FootL | Part::UpperArmL | Part::ForearmL => Side::Left,
            Part::ThighR | Part::ShankR | Part::FootR | Part::UpperArmR | Part::ForearmR => Side::Right,
        }
    }

    /// The limb class of the part.
    pub const fn limb_class(self) -> LimbClass {
        match self {
            Part::LowerTorso | Part::UpperTorso | Part::Neck | Part::Head => LimbClass::Trunk,
            Part::UpperArmL | Part::ForearmL | Part::UpperArmR | Part::ForearmR => LimbClass::Arm,
            _ => LimbClass::Leg,
        }
    }

    /// True when `other` is this part's parent or one of its children: the two overlap at
    /// their common joint, and neither's outline is a boundary of the body there.
    pub fn is_jointed_to(self, other: Part) -> bool {
        self.parent() == Some(other) || other.parent() == Some(self)
    }

    /// The part and every part below it in the tree: what moves when its joint angle changes.
    pub fn subtree(self) -> &'static [Part] {
        use Part::*;
        match self {
            LowerTorso => &Part::ALL,
            UpperTorso => &[UpperTorso, Neck, Head, UpperArmL, ForearmL, UpperArmR, ForearmR],
            Neck => &[Neck, Head],
            Head => &[Head],
            ThighL => &[ThighL, ShankL, FootL],
            ShankL => &[ShankL, FootL],
            FootL => &[FootL],
            ThighR => &[ThighR, ShankR, FootR],
            ShankR => &[ShankR, FootR],
            FootR => &[FootR],
            UpperArmL => &[UpperArmL, ForearmL],
            ForearmL => &[ForearmL],
            UpperArmR => &[UpperArmR, ForearmR],
            ForearmR => &[ForearmR],
        }
    }

    /// The parts this part is jointed to (see [`Part::is_jointed_to`]).
    pub fn jointed(self) -> &'static [Part] {
        use Part::*;
        match self {
            LowerTorso => &[UpperTorso, ThighL, ThighR],
            UpperTorso => &[LowerTorso, Neck, UpperArmL, UpperArmR],
            Neck => &[UpperTorso, Head],
            Head => &[Neck],
            ThighL => &[LowerTorso, ShankL],
            ShankL => &[ThighL, FootL],
            FootL => &[ShankL],
            ThighR => &[LowerTorso, ShankR],
            ShankR => &[ThighR, FootR],
            FootR => &[ShankR],
            UpperArmL => &[UpperTorso, ForearmL],
            ForearmL => &[UpperArmL],
            UpperArmR => &[UpperTorso, ForearmR],
            ForearmR => &[UpperArmR],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_are_in_topological_order() {
        for (i, part) in Part::ALL.iter().enumerate() {
            assert_eq!(part.index(), i);
            assert_eq!(Part::from_index(i), Some(*part));
            if let Some(parent) = part.parent() {
                assert!(parent.index() < i, "{} comes before its parent", part.name());
            }
        }
        assert_eq!(Part::from_index(PART_COUNT), None);
    }

    /// Whether `ancestor` is `part` or lies above it in the tree.
    fn descends_from(part: Part, ancestor: Part) -> bool {
        part == ancestor || part.parent().is_some_and(|parent| descends_from(parent, ancestor))
    }

    #[test]
    fn the_subtree_table_is_the_tree() {
        for part in Part::ALL {
            let expected: Vec<Part> =
                Part::ALL.into_iter().filter(|other| descends_from(*other, part)).collect();
            assert_eq!(part.subtree(), expected.as_slice(), "{}", part.name());
        }
    }

    #[test]
    fn the_jointed_table_is_the_tree() {
        for part in Part::ALL {
            let expected: Vec<Part> =
                Part::ALL.into_iter().filter(|other| part.is_jointed_to(*other)).collect();
            let mut table = part.jointed().to_vec();
            table.sort();
            assert_eq!(table, expected, "{}", part.name());
        }
    }

    #[test]
    fn jointed_parts_are_parent_and_child() {
        assert!(Part::ThighL.is_jointed_to(Part::LowerTorso));
        assert!(Part::LowerTorso.is_jointed_to(Part::ThighL));
        assert!(Part::ShankR.is_jointed_to(Part::FootR));
        assert!(!Part::ShankR.is_jointed_to(Part::FootL));
        assert!(!Part::ThighL.is_jointed_to(Part::ThighR));
    }
}
