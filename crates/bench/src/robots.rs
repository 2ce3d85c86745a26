//! The six arms of the thesis and its published figures for them: one table for every bench.

/// One robot of the thesis with its published figures and test data.
#[derive(Clone, Copy, Debug)]
pub struct ThesisRobot {
    /// File stem in the robots directory.
    pub file: &'static str,
    /// Name used in the thesis's tables.
    pub label: &'static str,
    /// Longer name (the environment report's).
    pub name: &'static str,
    /// Table 5.1, seconds per 100 000 FK calls in Python: standard, modified, simplified.
    pub fk_seconds: [f64; 3],
    /// Table 5.2: base colliders, link colliders, all pairs, kept pairs.
    pub collision: [usize; 4],
    /// Table 5.3 means: position error [m], orientation error (quaternion distance),
    /// quadratic error E, iterations.
    pub ik_means: [f64; 4],
    /// THESIS_CODE.md §5 IK test pair, initial and final, degrees (metres for prismatic
    /// joints), in the robot file's joint order.
    pub pair: (&'static [f64], &'static [f64]),
    /// Environment Search box (THESIS_CODE.md §1.6), centre and full edge lengths [m].
    pub search: ([f64; 3], [f64; 3]),
}

/// The six arms, in the thesis's table order.
pub const THESIS_ROBOTS: [ThesisRobot; 6] = [
    ThesisRobot {
        file: "ur3",
        label: "UR3",
        name: "UR3",
        fk_seconds: [13.32, 13.55, 5.66],
        collision: [1, 6, 21, 8],
        ik_means: [4.0e-16, 1.1e-14, 2.6e-31, 7.63],
        pair: (
            &[-110.0, -55.0, -85.0, -105.0, 80.0, 45.0],
            &[-60.0, -95.0, -115.0, -10.0, 40.0, -45.0],
        ),
        search: ([0.325, 0.0, 0.170], [0.20, 0.35, 0.30]),
    },
    ThesisRobot {
        file: "irb120",
        label: "IRB 120",
        name: "IRB 120",
        fk_seconds: [13.88, 14.39, 5.69],
        collision: [1, 6, 21, 7],
        ik_means: [1.2e-16, 1.2e-14, 4.6e-32, 6.86],
        pair: (
            &[-60.0, -20.0, 25.0, 40.0, 50.0, -45.0],
            &[40.0, 25.0, 15.0, -45.0, 60.0, 15.0],
        ),
        search: ([0.375, 0.0, 0.245], [0.20, 0.375, 0.375]),
    },
    ThesisRobot {
        file: "irb120_linear",
        label: "IRB 120 ext.",
        name: "IRB 120 + linear axis",
        fk_seconds: [16.34, 16.80, 5.98],
        collision: [2, 7, 36, 14],
        ik_means: [2.5e-16, 1.6e-14, 1.2e-31, 6.51],
        pair: (
            &[0.0, -10.0, -20.0, 25.0, 40.0, 50.0, -45.0],
            &[0.4, 40.0, 25.0, 15.0, -45.0, 60.0, 15.0],
        ),
        search: ([0.375, 0.4, 0.358], [0.20, 0.375, 0.375]),
    },
    ThesisRobot {
        file: "irb14000_left",
        label: "IRB 14000 L",
        name: "IRB 14000 L",
        fk_seconds: [17.33, 17.78, 7.59],
        collision: [6, 7, 78, 26],
        ik_means: [2.5e-16, 2.1e-5, 1.3e-31, 6.68],
        pair: (
            &[-15.0, -115.0, 90.0, 10.0, 15.0, 65.0, -115.0],
            &[-65.0, -40.0, 125.0, 15.0, -50.0, 90.0, -60.0],
        ),
        search: ([0.385, 0.185, 0.135], [0.175, 0.275, 0.225]),
    },
    ThesisRobot {
        file: "irb14000_right",
        label: "IRB 14000 R",
        name: "IRB 14000 R",
        fk_seconds: [17.32, 17.75, 7.57],
        collision: [6, 7, 78, 26],
        ik_means: [1.9e-16, 1.5e-5, 8.9e-32, 6.79],
        pair: (
            &[15.0, -115.0, -90.0, 10.0, 15.0, 65.0, -115.0],
            &[65.0, -40.0, -125.0, 15.0, 50.0, 90.0, -60.0],
        ),
        search: ([0.385, -0.185, 0.135], [0.175, 0.275, 0.225]),
    },
    ThesisRobot {
        file: "epson_ls3",
        label: "Epson LS3",
        name: "Epson LS3",
        fk_seconds: [10.17, 10.45, 3.38],
        collision: [1, 4, 10, 2],
        ik_means: [4.4e-16, 2.9e-14, 1.7e-31, 10.70],
        pair: (&[-40.0, 50.0, 0.0, -30.0], &[115.0, -20.0, 0.10, 15.0]),
        search: ([0.25, 0.0, 0.08], [0.20, 0.30, 0.12]),
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_5_2_counts_every_pair_of_colliders() {
        for t in THESIS_ROBOTS {
            let [base, links, all, kept] = t.collision;
            let n = base + links;
            assert_eq!(all, n * (n - 1) / 2, "{}", t.label);
            assert!(kept <= all, "{}", t.label);
        }
    }

    #[test]
    fn test_pairs_and_search_boxes_fit_the_robot_files() {
        let dir = crate::robots_dir(None);
        for t in THESIS_ROBOTS {
            let robot = armgym_kinematics::load_robot(&dir.join(format!("{}.toml", t.file)))
                .unwrap_or_else(|e| panic!("{}: {e}", t.file));
            assert_eq!(t.pair.0.len(), robot.dof(), "{}", t.label);
            assert_eq!(t.pair.1.len(), robot.dof(), "{}", t.label);
            assert!(t.search.1.iter().all(|&s| s > 0.0), "{}", t.label);
        }
    }
}
