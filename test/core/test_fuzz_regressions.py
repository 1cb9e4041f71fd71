"""
Regression tests for what the solver fuzzing (test_fuzz_solvers.py) found.

One named test per finding.
"""

from ik_core import Chain, choose_solver, solve, solve_batch, UnsupportedChain
import numpy as np
import pytest

from .kinematics_data import contains_config


def _custom_3r(a1=1.0, alpha1=-np.pi / 2):
    """Return the 3R lecture's robot with axis 1 moved: a1 (m) and α1 (rad) free."""
    return Chain.from_dh(a=[a1, 2.0, 1.5], alpha=[alpha1, np.pi / 2, 0.0], d=[1.0, 1.25, 0.75])


@pytest.mark.parametrize('a1', [1e-8, 1e-6, 1e-4])
def test_regression_pieper_nearly_intersecting_axes_1_2_lost_every_branch(a1):
    """
    a1 just above the exactness threshold.

    E = (R - F3)/(2 a1) cancelled (size/a1)² of the precision away.

    Before: ``auto`` chose pieper, whose candidates all failed the FK check (199 of 200 random
    targets answered "unreachable" at a1 = 1e-6 m).  Now pieper refuses such chains with the
    reason, and ``auto`` solves the idealized chain (axes 1-2 intersecting) with paden_kahan
    and refines every branch on the true chain.
    """
    chain = _custom_3r(a1=a1)
    with pytest.raises(UnsupportedChain, match='nearly intersect'):
        solve(chain, [1.7, 0.0, 1.8], solver='pieper')
    choice = choose_solver(chain)
    assert choice.name == 'paden_kahan' and choice.refine
    rng = np.random.default_rng(3)
    for q in rng.uniform(-np.pi, np.pi, (40, 3)):
        p = chain.fk_position(q)
        sol = solve(chain, p)
        assert contains_config(sol.q, q), (q, sol.q, sol.reason)
        assert np.all(np.linalg.norm(chain.fk_position(sol.q) - p, axis=1) <= 1e-6)


@pytest.mark.parametrize('alpha1', [1e-9, 1e-6, np.pi - 1e-6])
def test_regression_pieper_nearly_parallel_axes_1_2_lost_every_branch(alpha1):
    """
    Sin α1 just above 1e-12.

    Z_m = (z - F4)/sin α1 lost 1/sin²α1 of the precision (164 of 200 lost at 1e-6).

    Now the family records axes 1 ∥ 2 for idealization, pieper's elimination refuses the nearly
    parallel chain exactly, and pieper (requested or by auto) runs its reduced problem on the
    idealized (exactly parallel) chain, then refines on the true chain.
    """
    chain = _custom_3r(alpha1=alpha1)
    from ik_core.solvers import SOLVERS

    assert 'nearly parallel' in SOLVERS['pieper'].support(chain)
    for name in ('auto', 'pieper'):
        choice = choose_solver(chain, name)
        assert choice.name == 'pieper' and choice.refine
    rng = np.random.default_rng(4)
    for q in rng.uniform(-np.pi, np.pi, (40, 3)):
        p = chain.fk_position(q)
        sol = solve(chain, p)
        assert contains_config(sol.q, q), (q, sol.q, sol.reason)


def test_regression_pieper_batch_dropped_a_double_root_of_a_nearly_degenerate_quartic():
    """
    Axes 2 and 3 nearly coincide.

    The closure's coefficients (1e-7) cancel far below their magnitude (1).

    The tangent (double) root then splits into a complex pair with imaginary part 2.9e-5, above
    the near-real test of 1e-6: ``solve_batch`` answered "unreachable" while the scalar path
    found the branch (residual 2e-16).  Pairs within √(ε · magnitude / |coefficients|) are kept
    now. The two paths may still split the tangent differently (two branches 6e-5 rad apart, or one
    merged): both reach the target.
    """
    chain = Chain(
        [
            [0.0, 0.0, 1.0],
            [0.5326027495878005, 0.6540171957256862, -0.5372111492017121],
            [-0.5326027077117331, -0.6540171609295979, 0.5372112330803579],
        ],
        [
            [0.0, 0.0, 0.0],
            [-0.2082123670099519, 0.16955896556303546, 1e-07],
            [-0.20821249382115015, 0.16955896733160356, 1.625762907914e-07],
        ],
        [
            [-0.47199539429433945, 0.47871958361216704, 0.7403025787008473, 0.4949015664870502],
            [-0.41116829938391225, 0.6232694262783524, -0.6651885836726266, -0.10867044914258658],
            [-0.779846765298589, -0.6183549001446069, -0.09734598153226828, -0.6589360083198951],
            [0.0, 0.0, 0.0, 1.0],
        ],
    )
    target = np.array([-0.09226513971076988, -0.8509406594733347, 0.2757080764310697])
    batch = solve_batch(chain, target[None], solver='pieper')
    single = solve(chain, target, solver='pieper')
    assert batch.count[0] >= 1, batch.reasons[0]
    assert np.all(np.linalg.norm(chain.fk_position(batch[0].q) - target, axis=1) <= 1e-12)
    assert all(contains_config(single.q, q, tol=1e-4) for q in batch[0].q)


# A 0.1 m spherical-wrist arm whose axes 2 and 3 miss each other by 1e-12 m (the fuzz's
# intersecting_23, near = 1e-12)
_ARM_01 = Chain(
    [
        [0.16021416297716448, -0.818128926665578, 0.5522648652001644],
        [0.7415052042025201, 0.5385471155343273, -0.4001712589507583],
        [-0.8967022761251738, -0.4416644114201207, 0.029284393059288184],
        [0.0791387686631712, -0.6258714710442911, -0.7759007391589032],
        [-0.5315316099405186, 0.6319738850102234, -0.5639886136254219],
        [-0.34784372001688363, -0.2647795747775278, 0.8993867484155231],
    ],
    [
        [-0.23250307746388343, -0.021879166393254573, -0.12459109472530652],
        [-0.07322673547034517, -0.054425898285730995, -0.031630015636915455],
        [0.028097242005611967, 0.019164597769323936, -0.08631195636815603],
    ]
    + [[0.01257302210933933, -0.013210486329130189, 0.06404226504432821]] * 3,
    [
        [-0.632613074995402, 0.7650899144944678, -0.12015872870378475, 0.09097056911547229],
        [-0.31530161186485334, -0.39614099079881937, -0.8623556163001171, 0.1361326281929459],
        [-0.7073793825807245, -0.5076511973272371, 0.4918380535826149, -0.06186428816608382],
        [0.0, 0.0, 0.0, 1.0],
    ],
)


def test_regression_standard_dh_of_axes_1e12_apart_missed_the_chain_by_1e6():
    """
    The D–H x axis between axes 1e-12 m apart was the difference of the two feet.

    1e-5 rad off the common normal.

    Before: pieper's branches on this 0.1 m arm all missed the pose by 1.1e-6 m (> the 1e-6 m
    tolerance: "no candidate passed the FK check"), because its D–H model (α2, θ3 offset built on
    that x axis) was not the chain.  Now x_i is z_{i-1} × z_i for non-parallel axes (the feet only
    pick its sign), and otherwise the feet's difference with its z_{i-1} part removed: the D–H
    model is the chain to rounding.
    """
    from ik_core.model.dh import standard_dh_from_chain

    dh = standard_dh_from_chain(_ARM_01)
    rng = np.random.default_rng(5)
    for q in rng.uniform(-np.pi, np.pi, (20, 6)):
        assert np.max(np.abs(dh.fk(q) - _ARM_01.fk(q))) <= 1e-14  # was 7e-6
    q_gen = np.array([0.86055566, -1.44647274, -2.88414841, -3.03774646, 1.96833496, 2.59341978])
    sol = solve(_ARM_01, _ARM_01.fk(q_gen), solver='pieper')
    assert sol.count == 8 and np.all(sol.residual <= 1e-14), (sol.residual, sol.reason)
    assert contains_config(sol.q, q_gen)


def _arm_1km():
    """
    Return a 1000 m spherical-wrist arm whose axes 2 and 3 miss by 1e-6 m.

    1e-9 of its size: "intersecting" to the structure test.
    """
    points = np.array(
        [
            [-2.3250307746388343, -0.21879166393254573, -1.2459109472530652],
            [-0.7322673547034516, -0.5442589828573099, -0.31630015636915454],
            [0.28097241949599777, 0.19164597798922572, -0.8631195629208004],
        ]
        + [[0.1257302210933933, -0.1321048632913019, 0.6404226504432821]] * 3
    )
    home = _ARM_01.home.copy()
    home[:3, 3] = [909.7056911547228, 1361.326281929459, -618.6428816608381]
    return Chain(_ARM_01.axes, 1000.0 * points, home)


def test_regression_dual_quaternion_wrist_took_the_position_residual_into_its_angles():
    """
    Step 3 aimed the wrist at a point 1 m along k6 from the reached wrist centre.

    The 1e-6 m position residual became 1e-6 rad.

    Before: on this 1000 m arm every dual_quaternion branch missed the pose by 1.9e-3 to 2.9e-3 m
    (the wrist angles 1e-6 rad off, times the 1000 m tool lever) and the answer at tolerance 1e-3 m
    was empty, while the same arm at 1 m had all 8 branches.  Now v6 is the direction of the
    target's axis-6 line moved back by q̂_123 (eq. (6)): the wrist angles do not depend on how
    exactly the wrist centre was reached.
    """
    chain = _arm_1km()
    q_gen = np.array([0.86055566, -1.44647274, -2.88414841, -3.03774646, 1.96833496, 2.59341978])
    target = chain.fk(q_gen)
    sol = solve(chain, target, solver='dual_quaternion', position_tolerance=1e-3)
    assert sol.count == 8, sol.reason
    # the position step's own miss (axes 2, 3 1e-6 m apart), not 1e-3
    assert np.all(sol.residual <= 1e-5), sol.residual
    assert contains_config(sol.q, q_gen, tol=1e-8)
    ref = solve(chain, target, solver='pieper', position_tolerance=1e-3)
    assert all(contains_config(ref.q, q, tol=1e-8) for q in sol.q)


def test_regression_pieper_nearly_parallel_axes_2_3_put_the_dh_frames_1e6_m_out():
    """
    Axes 2 and 3 at 8e-7 rad.

    The common normal's feet, where the D–H frames sit, are 1.3e6 m out along them.

    D–H levers that long would make F3 = |u|² + a1² cancel 1e12 m² down to 1 m² and every branch
    miss the pose, so pieper refuses D–H levers above size/CONDITION_RATIO; pieper and
    paden_kahan asked for solve the chain on its idealized family (axes 2 ∥ 3) and refine, auto
    runs the general elimination on the true chain.
    """
    chain = Chain(
        [
            [0.16021416297716448, -0.818128926665578, 0.5522648652001644],
            [0.7415052042025201, 0.5385471155343273, -0.4001712589507583],
            [-0.741505350271208, -0.5385465117272039, 0.4001718008876112],
            [0.0791387686631712, -0.6258714710442911, -0.7759007391589032],
            [-0.5315316099405186, 0.6319738850102234, -0.5639886136254219],
            [-0.34784372001688363, -0.2647795747775278, 0.8993867484155231],
        ],
        [
            [-2.3250307746388343, -0.21879166393254573, -1.2459109472530652],
            [-0.7322673547034516, -0.5442589828573099, -0.31630015636915454],
            [0.4116305363741328, 1.0425133694426776, -0.12853466294403426],
        ]
        + [[0.1257302210933933, -0.1321048632913019, 0.6404226504432821]] * 3,
        np.vstack(
            [
                np.column_stack(
                    [
                        _ARM_01.home[:3, :3],
                        [0.9097056911547228, 1.361326281929459, -0.6186428816608381],
                    ]
                ),
                [0.0, 0.0, 0.0, 1.0],
            ]
        ),
    )
    q_gen = np.array([0.86055566, -1.44647274, -2.88414841, -3.03774646, 1.96833496, 2.59341978])
    target = chain.fk(q_gen)
    from ik_core.solvers import SOLVERS

    assert 'D–H frames lie' in (SOLVERS['pieper'].support(chain) or '')
    for name in ('auto', 'pieper', 'paden_kahan'):
        choice = choose_solver(chain, name)
        # auto: the general elimination on the true chain (8e-7 rad from the family)
        assert choice.refine == (name != 'auto'), (name, choice.why)
        sol = solve(chain, target, solver=name)
        assert sol.count == 8 and np.all(sol.residual <= 1e-12), (name, sol.reason)
        assert contains_config(sol.q, q_gen), name


def test_regression_pieper_lost_a_tangent_branch_of_axes_1e11_rad_from_parallel():
    """
    Axes 2 and 3 of a 0.1 m arm 1e-11 rad from parallel.

    Taken as parallel by the D–H frames, exact to 1e-9.

    The target is FK at a double root (the elbow stretched, θ3 ≈ 1e-10).  The model's 1e-12 m miss
    puts it just outside the model's workspace: the double root split into t = ±2.3e-6 i, above the
    kept split √(ε · magnitude / |b|), and pieper answered "unreachable" while paden_kahan found
    the branch.  The kept split now also covers the model's measured miss (model_miss · magnitude);
    the FK check judges the pair.
    """
    chain = Chain(
        [
            [-0.7495768210882333, -0.5975934847268614, -0.2846341797804071],
            [-0.9141490681831038, -0.10496149644078663, -0.3915540389331644],
            [0.9141490681857625, 0.10496149643367327, 0.39155403892886387],
            [0.26663993258126634, 0.9545749358144424, -0.13300315134578955],
            [-0.5628049309897545, 0.04218684569423592, -0.8255124951834397],
            [-0.26621620669751633, 0.8053818352398316, 0.5296121512553371],
        ],
        [
            [-0.02812874181513504, -0.06680463461089502, -0.10551505512051214],
            [-0.039080097723465476, 0.04819453885067859, -0.02385536065733667],
            [0.09577587029597641, -0.019980212906658, 0.0024259565076664626],
        ]
        + [[0.20409191213851827, -0.2555665031314182, 0.04180988467257789]] * 3,
        [
            [0.17482155151397713, 0.9637307886498703, 0.20164422167407817, 0.1081274361577041],
            [-0.9517498642896811, 0.21786684043530563, -0.21611625497243528, -0.42242848739701516],
            [-0.2522094783128093, -0.15413308161143083, 0.9553184663776497, 0.06945446062467786],
            [0.0, 0.0, 0.0, 1.0],
        ],
    )
    q_gen = np.array([0.67001234, 1.44196942, 0.31350804, -3.03774646, 1.96833496, 2.59341978])
    sol = solve(chain, chain.fk(q_gen), solver='pieper')
    assert sol.count >= 1, sol.reason
    # a tangent: √(model error / size) in angle, see test_fuzz_solvers
    assert contains_config(sol.q, q_gen, tol=1e-4)


@pytest.mark.parametrize('alpha2', [1e-8, 1e-5, np.pi - 1e-8])
def test_regression_dual_quaternion_divided_by_zero_when_axes_2_3_meet_nearly_parallel(alpha2):
    """
    Axes 2 and 3 intersect (a2 = 0) at 1e-8 rad.

    SR{ω3∘ω2}² rounds to 1 and eq. (11) divided 0 by 0.

    Before: RuntimeWarnings (divide by zero, invalid value) and inf/NaN arithmetic in the
    candidates; at 1e-5 rad the divisions were finite but ill-conditioned.  Now dual_quaternion
    refuses angles with sin below CONDITION_SIN with the reason, ``auto`` still solves the chain,
    and eq. (11) called on exactly coincident axes returns no candidate (infeasible) without
    warnings.
    """
    import warnings

    from ik_core.solvers.dual_quaternion import intermediate_vectors

    chain = Chain.from_dh(a=[1.0, 0.0, 1.5], alpha=[-np.pi / 2, alpha2, 0.0], d=[1.0, 1.25, 0.75])
    q = np.array([0.3, -1.1, 2.0])
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        with pytest.raises(UnsupportedChain, match='eq. \\(11\\)'):
            solve(chain, chain.fk_position(q), solver='dual_quaternion')
        sol = solve(chain, chain.fk_position(q))
        assert sol.count >= 1 and np.all(sol.residual <= 1e-6), sol.reason
        w = np.array([0.0, 0.0, 1.0])
        t, feasible, _ = intermediate_vectors(
            w, w, np.array([[1.0, 0.0, 0.5]]), np.array([[0.0, 1.0, 0.5]])
        )
        assert not feasible.any() and np.all(np.isfinite(t))


@pytest.mark.parametrize(
    'urdf', ['custom_3R_new.urdf', 'custom_3R_new_0.urdf', 'dq_6r.urdf', 'ur5e.urdf']
)
@pytest.mark.parametrize('far', [1e300, -1.7e308, 1e100, 1e9])
def test_regression_a_1e300_m_target_overflowed_in_every_solver(urdf_dir, urdf, far):
    """
    A target 1e300 m away.

    Overflow / invalid-value RuntimeWarnings from pieper, the subproblems and linalg (in the node
    log).

    Now a target beyond FAR_FACTOR (1e6) reach bounds (the sum of its links from joint 1's axis
    point; 1e9 m here) is answered "unreachable" with that reason before any solver runs, by
    ``solve``, ``solve_batch`` (also among reachable targets) and ``IkSession.solve_point``, with
    no warning.
    """
    import warnings

    from ik_core import load_urdf
    from ik_core.session import IkSession
    from ik_core.solvers import SOLVERS

    chain = load_urdf(str(urdf_dir / urdf))
    p = np.array([far, 0.5 * far, -far])
    target = (
        p if chain.n == 3 else np.vstack([np.column_stack([np.eye(3), p]), [0.0, 0.0, 0.0, 1.0]])
    )
    near = (
        chain.fk_position(np.full(chain.n, 0.3))
        if chain.n == 3
        else chain.fk(np.full(chain.n, 0.3))
    )
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        for solver in ('auto', *SOLVERS):
            try:
                sol = solve(chain, target, solver=solver)
            except UnsupportedChain:
                continue
            assert sol.count == 0 and "beyond the arm's reach" in sol.reason, (solver, sol.reason)
            bat = solve_batch(
                chain, np.stack([near, target, near]), solver=solver, respect_limits=False
            )
            assert list(bat.count[[1]]) == [0] and "beyond the arm's reach" in bat.reasons[1]
            assert (
                bat.count[0] >= 1
                and bat.count[2] == bat.count[0]
                and np.allclose(bat[0].q, bat[2].q)
            ), solver
        result = IkSession(chain).solve_point(p)
        assert not result.ok and "beyond the arm's reach" in result.error


def test_regression_three_parallel_arm_1000_m_within_exactness_lost_most_poses():
    """
    A 1000 m UR-like arm whose axes 5 and 6 miss by 4.3e-7 m and axes 3, 4 tilt 1e-9 rad.

    "exact" to the structure tests.

    Found by the UR-family fuzz (long profile).  Before: solved as exact, the branches missed by up
    to 2.2e-6 m (1e-9 of the size) and 42 of 50 random poses had no branch within the 1e-6 m
    tolerance.  Now a chain deviating from its family by more than REFINE_DEVIATION (1e-12) is
    solved on its idealized copy and every branch refined on the true chain.
    """
    chain = Chain(
        [
            [0.2749079399193394, -0.8575808007697356, -0.4347192136545657],
            [-0.8467446225076862, -0.0017580233863818773, -0.5319966669144545],
            [-0.8467446224353287, -0.0017580224790961268, -0.5319966670326194],
            [-0.8467446228627471, -0.0017580226526495769, -0.5319966663517517],
            [0.44903667378278017, -0.5386161147457716, -0.7129226792116147],
            [-0.4378284974810551, -0.8281690283775879, 0.3499175148940158],
        ],
        [
            [-644.8582497279583, 260.7555054379195, -40.065472928179105],
            [-52.76904821336818, -60.002116285502396, 944.3337018216996],
            [294.9467263377871, 1134.3608872983234, 166.12945625531853],
            [1162.32782535027, -962.3173624105707, -387.2798231685502],
            [-340.6137366697352, -648.2608835090537, -1415.221748553239],
            [9.524605976794392, -1068.2491947021638, -1971.1263780965742],
        ],
        [
            [-0.16905032324336078, 0.9851721351364976, -0.02928911678268154, -1034.5965462869],
            [0.9798740070677753, 0.17119336825419562, 0.10266333785107862, -1731.8689232954343],
            [0.1061551623062045, -0.011344373776354999, -0.9942848619482073, -2490.410343166247],
            [0.0, 0.0, 0.0, 1.0],
        ],
    )
    assert choose_solver(chain).refine
    rng = np.random.default_rng(0)
    for q in rng.uniform(-np.pi, np.pi, (20, 6)):
        sol = solve(chain, chain.fk(q))
        assert sol.count >= 1 and np.all(sol.residual <= 1e-9), sol.reason
        assert contains_config(sol.q, q, tol=1e-6)


def test_regression_pieper_lost_a_tangent_wrist_centre_at_theta3_near_pi():
    """
    A 6R arm, axes 2 and 3 1e-12 rad from parallel.

    The wrist centre at a tangent with θ3 (D–H) ≈ π.

    The closure quartic's t⁴ coefficient was 2e-13 of the others (t = tan(θ3/2) ≈ 5e12): above the
    "vanishes" test, so θ3 = π was not tried, and the double root at t = ∞ had split into the pair
    ±2.3e6 i, so both branches through the generating configuration were lost (found by the 6R
    fuzz, 1500 derandomized examples).  θ3 = π is now a candidate whenever that coefficient is
    below 1e-6 of the others; the single-target path hands such targets to the general one.
    """
    axes = np.array(
        [
            [0.470714445298225, 0.8203564303705381, -0.3247202459614939],
            [0.6774485704983351, 0.3948885926493651, -0.6205855571354897],
            [-0.6774485704988681, -0.3948885926485203, 0.6205855571354454],
            [-0.3044276216691661, 0.6409652210455391, -0.7046186263326414],
            [0.5654426888117832, -0.47369167724318206, -0.675196830990669],
            [-0.47570596483836963, -0.8369718376996369, -0.2705216773474701],
        ]
    )
    points = np.array(
        [
            [-0.047632237192333934, 2.5223274107494347, 0.8262182491746161],
            [0.27778052697538275, -0.6574310585061062, 1.3924692044318112],
            [-0.5062891144787869, 1.569949132247599, -0.39836128088991196],
            [-0.8028369359828766, 0.2428499070790021, -1.656345427042233],
            [-0.8028369359828766, 0.2428499070790021, -1.656345427042233],
            [-0.8028369359828766, 0.2428499070790021, -1.656345427042233],
        ]
    )
    home = np.array(
        [
            [0.753094316233568, -0.6554935482275864, 0.056366293906050885, -0.7115341105546509],
            [-0.6490765327545928, -0.7262539545335157, 0.22639533597604453, -0.11100912215158212],
            [-0.10746443822944612, -0.20708307935811401, -0.9724032048279102, -1.6282160876091114],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )
    chain = Chain(axes, points, home)
    target = np.array(
        [
            [0.012395584639273486, 0.9934293928216901, -0.11377341938862197, -2.754058288297631],
            [0.5669919126161551, -0.10070470138542328, -0.8175443316094537, 2.1229510868404917],
            [-0.8236300871807233, -0.05437466870521131, -0.5645147251346719, -0.8665982318651729],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )
    q_gen = np.array(
        [
            2.264420081346735,
            2.6278645257488096,
            1.454959804045437,
            1.743798072045628,
            1.3576369379793922,
            2.6099102699604435,
        ]
    )
    for solve_one in (
        lambda: solve(chain, target, solver='pieper'),
        lambda: solve_batch(chain, target[None], solver='pieper')[0],
    ):
        sol = solve_one()
        assert contains_config(sol.q, q_gen, 1e-4), sol.q
        assert sol.count == solve(chain, target, solver='paden_kahan').count == 4


def test_regression_generic_wrist_centre_tangent_with_axes_2_3_4e4_rad_from_parallel():
    """
    A 6R spherical wrist whose axes 2, 3 miss parallel by 1e-4 m / 0.237 m.

    Too far to be idealized as parallel_23.

    It is solved exactly as a generic first three (Pieper's quartic for the wrist centre).  At a
    double-root target (the elbow at a tangent) all three solvers returned 4 branches, none within
    2.4 rad of the generating configuration: the tangent pair was lost.  The D–H frames lie 397 m
    out along axes 2, 3, so F3's constant term (d2² + d3² + 2 d2 c_α2 d3) cancels from 3e5 m² down
    to the arm's size²: the coefficients carried ε·(d/size)² of rounding, the pair split into
    ±2.9e-5 i and the kept tolerance (from ε·magnitude after the cancellation) dropped it.
    ``closure_rounding`` now counts the sizes before cancellation.  The chain is the fuzz
    strategy's (wrist_6r_chains: seed 1000000, scale 0.2371…, parallel_23, near 1e-4, random
    wrist), rebuilt here.
    """
    from .fuzz_strategies import build_wrist_6r_chain

    chain = build_wrist_6r_chain(1000000, 0.23713737056616552, 'parallel_23', 1e-4, 'random')
    q_gen = np.array([0.67001234, 1.44196942, 0.79982026, -3.03774646, 1.96833496, 2.59341978])
    target = chain.fk(q_gen)
    for name in ('pieper', 'paden_kahan', 'auto'):  # dual_quaternion refuses it: axes 2, 3 skew
        for sol in (
            solve(chain, target, solver=name, respect_limits=False),
            solve_batch(chain, target[None], solver=name, respect_limits=False)[0],
        ):
            # the fuzz's tangent bound for this arm
            assert contains_config(sol.q, q_gen, 1.5e-3), (
                name,
                sol.q,
            )
            # 2 simple wrist centres + the merged tangent one, × 2 wrist flips
            assert sol.count == 6, (
                name,
                sol.q,
            )
    # the 3R position problem of the same arm, through pieper's 3R kernel (which must hand this
    # root on)
    from ik_core.model.families import classify_chain
    from ik_core.solvers.spherical_wrist import position_subchain, wrist_center_targets

    fam = classify_chain(chain)
    sub = position_subchain(chain, fam.wrist_center)
    centre = wrist_center_targets(chain, fam.wrist_center, target[None])[0]
    sol3 = solve(sub, centre, solver='pieper', respect_limits=False)
    assert contains_config(sol3.q, q_gen[:3], 1.5e-3), sol3.q
    assert sol3.count == 3


def test_regression_tangent_pair_near_theta3_pi_judged_in_theta_not_in_t():
    """
    A 1 mm 3R arm (a1 = 0.1 mm, α2 = 0.1 rad) at a double root near θ3 = π (t = tan(θ3/2) ≈ −73.8).

    Found by IK_FUZZ_LONG=1 (dh_3r_chains seed 4).  The tangent pair split into −73.845 ± 4e-4 i:
    in θ a split of 1.5e-7 rad, but the near-real test was relative to 1 + |t| (5.4e-6 > 1e-6) and
    dropped it; pieper returned 2 branches, the nearest 0.61 rad from the generating configuration.
    The test is now relative to 1 + |t|² (dθ = 2 dt/(1 + t²)), in the vectorized and the scalar
    path.
    """
    from .fuzz_strategies import build_dh_3r_chain

    chain = build_dh_3r_chain(
        4,
        0.001,
        ['tiny', 'random', 'random'],
        ['random', 'random', 'zero'],
        ['random', 'tiny'],
        1e-4,
        'standard',
    )
    q_gen = np.array([2.81894761, -1.18229786, 1.35316895])
    target = chain.fk_position(q_gen)
    for sol in (
        solve(chain, target, solver='pieper'),
        solve_batch(chain, target[None], solver='pieper')[0],
    ):
        assert sol.count == 3, sol.q  # two simple branches and the merged tangent pair
        assert contains_config(sol.q, q_gen, 1e-6), sol.q


def test_regression_refined_candidate_wandering_onto_another_branch_is_dropped():
    """
    Check a UR-like arm that is idealized and refined.

    three_parallel_6r_chains seed 29767: 3.3 cm, random wrist, 1e-12 tilt.

    Found by IK_FUZZ_LONG=1 (units test).  One idealized candidate (the other θ1) has no
    counterpart on the true chain: Gauss–Newton wandered from it for 15 steps and stopped 2.7e-4 m
    (8e-6 of the size) from another branch — inside the FK tolerance but 1e-5 rad from that branch,
    too far to merge.  At 1000× the size it was a fifth branch; at 1× it converged onto a branch
    and flagged it ``double_root`` (no tangent there).  Now rows not converged keep iterating up to
    REFINE_MAX_ITERATIONS and are dropped if still off, and a candidate that ends on another's
    branch from a start far from it is dropped, not merged.
    """
    from .fuzz_strategies import build_three_parallel_chain

    chain = build_three_parallel_chain(
        29767, 0.033323566044276866, '56_intersecting', 1e-12, 'random'
    )
    big_home = chain.home.copy()
    big_home[:3, 3] *= 1000.0
    big = Chain(chain.axes, chain.points * 1000.0, big_home)
    q_gen = np.array(
        [
            -1.8201522034798914,
            -1.9954704001853882,
            1.1561061496392633,
            -2.386562385188882,
            2.435709814344106,
            2.424235750510339,
        ]
    )
    target = chain.fk(q_gen)
    big_target = target.copy()
    big_target[:3, 3] *= 1000.0
    small, large = solve(chain, target), solve(big, big_target, position_tolerance=1e-3)
    assert small.count == large.count == 4, (small.q, large.q)
    assert np.allclose(small.q, large.q, atol=1e-9)
    assert all(f == {'refined'} for f in small.flags + large.flags), (small.flags, large.flags)
    assert contains_config(small.q, q_gen, 1e-9)


def test_regression_wrist_near_its_fold_keeps_both_pk2_solutions():
    """
    A random (non-orthogonal) spherical wrist 1e-5 from singular.

    Wrist_6r_chains seed 63748, intersecting_12.

    Found by IK_FUZZ_LONG=1.  PK2's two wrist solutions lay 3e-4 rad apart with γ² below PK_TOL
    (1e-9), which the vectorized PK2 took for a tangent: one point between them, 1.5e-4 rad from
    each, so solve_batch returned one branch and lost the generating configuration, while the
    scalar fast path found both.  PK2 now returns both wherever γ survives the rounding snap; a
    true tangent (one solution) is flagged ``double_root``.
    """
    from .fuzz_strategies import build_wrist_6r_chain

    chain = build_wrist_6r_chain(63748, 1.0, 'intersecting_12', 0.0, 'random')
    q_gen = np.array([-2.22833351, -1.53530687, 1.9662973, -1.45214474, 0.76819649, -0.55357485])
    target = chain.fk(q_gen)
    single, batch = solve(chain, target), solve_batch(chain, target[None])[0]
    for sol in (single, batch):
        assert contains_config(sol.q, q_gen, 1e-6), sol.q
    assert single.count == batch.count == 2 and np.allclose(single.q, batch.q, atol=1e-9)


def test_regression_flat_fold_tangent_pair_split_by_rounding_is_kept():
    """
    A 1 m 3R arm with axes 2, 3 1e-4 rad from antiparallel (dh_3r_chains seed 117).

    At exact double roots.

    Found by IK_FUZZ_LONG=1.  Its fold is flat, so the rounding of the target alone split each
    tangent pair of the quartic into ±1.3e-6 i (in θ), above the 1e-6 near-real test: both solvers'
    paths lost the generating configuration (12 of 200 double roots).  Pairs within NEAR_REAL_PAIR
    = 1e-4 are now candidates, judged by FK.
    """
    from .fuzz_strategies import build_dh_3r_chain, singular_configuration, wrist_point

    chain = build_dh_3r_chain(
        117, 1.0, ['random'] * 3, ['random'] * 3, ['random', 'pi_minus_tiny'], 1e-4, 'standard'
    )
    for seed in (4, 54):
        q_sing = singular_configuration(chain, np.random.default_rng(seed), wrist_point(chain))
        target = chain.fk_position(q_sing)
        for sol in (solve(chain, target), solve_batch(chain, target[None])[0]):
            # the tangent bound √(tol/size) of the fuzz
            assert contains_config(sol.q, q_sing, 1e-3), (
                seed,
                sol.q,
            )
            assert any('double_root' in f for f in sol.flags), sol.flags


def test_regression_pieper_model_missing_the_chain_is_refined():
    """
    A 3R arm with axes 2, 3 1.8e-8 rad from parallel (dh_3r_chains seed 3, 562 m).

    And the same ×1000.

    Found by IK_FUZZ_LONG=1 (units test).  Pieper's D–H model missed the chain by 2e-9 of its size
    at 1000 km (the common normal's foot between nearly parallel axes is ill-defined): both
    branches 2.1 mm off, above the 1 mm tolerance, so the large arm had no branch while the small
    one had two.  A solver whose model misses the chain by more than REFINE_DEVIATION now refines
    its branches on the true chain.
    """
    from .fuzz_strategies import build_dh_3r_chain

    chain = build_dh_3r_chain(
        3, 562.341325190349, ['random'] * 3, ['random'] * 3, ['random', 'tiny'], 1e-5, 'standard'
    )
    home = chain.home.copy()
    home[:3, 3] *= 1000.0
    big = Chain(chain.axes, chain.points * 1000.0, home)
    q_gen = np.array([0.86055566, -1.44647274, -2.88414841])
    small = solve(chain, chain.fk_position(q_gen))
    large = solve(big, big.fk_position(q_gen), position_tolerance=1e-3)
    assert choose_solver(big).refine
    assert small.count == large.count == 2 and np.allclose(small.q, large.q, atol=1e-9)
    assert np.all(large.residual < 1e-12 * big.scale)
    assert contains_config(large.q, q_gen, 1e-9)


def test_regression_dual_quaternion_keeps_tangent_targets_of_a_nearly_exact_chain():
    """
    A 2.3 cm spherical-wrist arm whose axes 2, 3 miss by 1e-12 m (wrist_6r_chains seed 1592523).

    At double roots.

    Found by IK_FUZZ_LONG=1.  The miss is 3e-11 of the size, but the exactness test compared it in
    metres with 1e-12, so the chain was taken as exact; at a tangent target the trilateration of
    eq. (9) (near axis 1, which magnifies) came out z² = -2e-9 r1², beyond its 1e-9, and
    dual_quaternion answered "unreachable" (21 of 300). The deviation is now relative (the chain is
    idealized and refined) and eq. (9)/(11) infeasible by less than 1e-6 give their closest point
    as a candidate for the FK check.
    """
    from .fuzz_strategies import build_wrist_6r_chain, singular_configuration, wrist_point

    chain = build_wrist_6r_chain(1592523, 0.01, 'intersecting_23', 1e-12, 'random')
    assert choose_solver(chain, 'dual_quaternion').refine
    for seed in (7, 25):
        rng = np.random.default_rng(seed)
        q = rng.uniform(-np.pi, np.pi, 6)
        q[:3] = singular_configuration(chain, rng, wrist_point(chain))
        for solver in ('dual_quaternion', 'paden_kahan'):
            sol = solve(chain, chain.fk(q), solver=solver)
            assert sol.count > 0, (solver, sol.reason)
            # √(tol/size), the fuzz's tangent bound
            assert contains_config(sol.q[:, :3], q[:3], 7e-3), (
                solver,
                sol.q,
            )


def test_regression_newton_on_a_flat_closure_gave_an_angle_of_4e17_rad_and_a_wrong_branch():
    """
    A 1 m 3R arm whose axes 2, 3 coincide to 1e-12 m and 6e-11 deg (dh_3r_chains seed 165398).

    At double roots.

    Found by IK_FUZZ_LONG=1: a WRONG answer.  The closure is flat there, a Newton step on it sent
    θ3 to ±4e17 rad; FK checked that angle and passed it, then finalize wrapped it to (-π, π],
    which keeps none of its digits: the branch returned missed the target by 0.52 m (74 of 400
    double roots).  Newton steps (pieper's polish and the refinement) now stay in [-π, π], the
    scalar path wraps before its FK check, and finalize checks the wrapped angles, which are the
    ones it returns.
    """
    from .fuzz_strategies import build_dh_3r_chain, fk_error, singular_configuration, wrist_point

    chain = build_dh_3r_chain(
        165398,
        1.0,
        ['random', 'tiny', 'random'],
        ['random', 'zero', 'zero'],
        ['random', 'tiny'],
        1e-12,
        'standard',
    )
    for seed in (7, 11, 23):
        q_sing = singular_configuration(chain, np.random.default_rng(seed), wrist_point(chain))
        target = chain.fk_position(q_sing)
        for sol in (
            solve(chain, target, solver='pieper'),
            solve_batch(chain, target[None], solver='pieper')[0],
        ):
            assert sol.count > 0
            dp, _ = fk_error(chain, sol.q, target)
            assert np.all(dp <= 1e-9), (seed, dp, sol.q)
            assert np.all(np.abs(sol.q) <= np.pi)


def test_axes_2_3_coinciding_to_rounding_give_the_joint3_free_representative():
    """
    The chain of the test above (axes 2, 3 coincide to 1e-12 m and 6e-11 deg) at random targets.

    Its closure is zero to within its own error, so its roots were noise: 1 to 3 branches flagged
    double_root, varying from target to target.  A closure within FLAT_CLOSURE times its error of
    zero is now taken as identically zero, as for exactly coincident axes: q3 = 0 as the
    representative, flagged ``joint3_free``.
    """
    from .fuzz_strategies import build_dh_3r_chain, fk_error

    chain = build_dh_3r_chain(
        165398,
        1.0,
        ['random', 'tiny', 'random'],
        ['random', 'zero', 'zero'],
        ['random', 'tiny'],
        1e-12,
        'standard',
    )
    rng = np.random.default_rng(3)
    for q in rng.uniform(-np.pi, np.pi, (20, 3)):
        target = chain.fk_position(q)
        for sol in (
            solve(chain, target, solver='pieper'),
            solve_batch(chain, target[None], solver='pieper')[0],
        ):
            assert sol.count == 1 and 'joint3_free' in sol.flags[0], (sol.q, sol.flags)
            assert np.all(fk_error(chain, sol.q, target)[0] <= 1e-9)


@pytest.mark.parametrize(
    'scale, tiny, solver',
    [
        (0.1, 1e-4, 'paden_kahan'),
        (0.01, 1e-4, 'paden_kahan'),
        (0.005623413251903491, 1e-5, 'dual_quaternion'),
    ],
)
def test_regression_pk2_with_nearly_parallel_axes_lost_its_digits(scale, tiny, solver):
    """
    Axes 2, 3 intersecting at 1e-3 rad (dh_3r_chains seed 0: a2 = 0, α2 = 1e-4 m / scale).

    Solved by PK2.

    Found by IK_FUZZ_LONG=1.  PK2's α and β grow like 1/sin of the angle between the axes and
    cancelled in γ² = (1 − α² − β² − 2αβb)/s²: an error of ε/s⁴ (2e-4 at s = 1e-3).  The branches
    were 1.4e-4 rad from the generating configuration (inside the FK tolerance of a 0.1 m arm), and
    solve and solve_batch differed by 1e-8.  ``pk2_plane_terms`` rearranges the terms (ε/s³ in γ²).
    The dual-quaternion eq. (11) is the same computation (its e1, e2, e3² are PK2's α, β, γ²): 2e-6
    rad off at 1.8e-3 rad, same fix.
    """
    from .fuzz_strategies import build_dh_3r_chain

    chain = build_dh_3r_chain(
        0, scale, ['random', 'zero', 'tiny'], ['random'] * 3, ['random', 'tiny'], tiny, 'standard'
    )
    q_gen = np.array([0.86055566, -1.44647274, -2.88414841])
    target = chain.fk_position(q_gen)
    single, batch = (
        solve(chain, target, solver=solver),
        solve_batch(chain, target[None], solver=solver)[0],
    )
    for sol in (single, batch):
        assert contains_config(sol.q, q_gen, 1e-8), sol.q
        assert np.all(sol.residual < 1e-12 * chain.scale)
    assert single.count == batch.count and np.allclose(
        np.sort(single.q, axis=0), np.sort(batch.q, axis=0), atol=1e-9
    )


def test_regression_pieper_parallel_12_tangent_height_beyond_sin_1_by_the_models_miss():
    """
    Axes 1, 2 1e-12 rad from antiparallel, the target at the tangent sin θ3 = -1.

    Found by the long fuzz: the model (axes snapped parallel) misses the chain by 5.6e-13 of its
    size, and the height gave sin θ3 = -1 - 1.2e-12, beyond the 1e-12 allowed: "unreachable".
    Now the allowance includes the model's miss and the height's rounding.
    """
    from .fuzz_strategies import build_dh_3r_chain

    chain = build_dh_3r_chain(
        12069574,
        1.7782794100389228,
        ['random'] * 3,
        ['random', 'random', 'zero'],
        ['pi_minus_tiny', 'random'],
        1e-12,
        'standard',
    )
    q = np.array([-2.0150715, -0.94317372, 0.90096721])
    p = chain.fk_position(q)
    for sol in (solve(chain, p), solve_batch(chain, p[None])[0]):
        assert len(sol.q), sol.reason
        assert np.all(np.linalg.norm(chain.fk_position(sol.q) - p, axis=1) <= 1e-9)
        assert np.min(np.max(np.abs(np.angle(np.exp(1j * (sol.q - q)))), axis=1)) <= 1e-4


def test_near_intersecting_12_arm_near_a_fold_keeps_the_generating_pair():
    """
    A 6R spherical wrist, axes 1, 2 1e-4 m from meeting on a 1 cm arm, near a fold.

    The idealized chain has no real branch near this configuration (its position Jacobian is
    nearly singular): auto solves the true chain with the general elimination.
    """
    from .fuzz_strategies import build_wrist_6r_chain

    chain = build_wrist_6r_chain(157, 0.01, 'intersecting_12', 1e-4, 'random')
    q = np.array([-2.30637759, -2.69504605, -2.85443384, 2.33631892, 0.09231823, 2.32930744])
    sol = solve(chain, chain.fk(q))
    assert contains_config(sol.q, q), sol.q


def test_regression_three_parallel_skew_56_idealized_as_intersecting_lost_branches():
    """
    Axes 5, 6 skew by 0.2 % of the size, axes 3, 4 1e-6 rad off parallel.

    Found by the long fuzz (test_fuzz_units_do_not_matter: 2 branches at 1 m, 1 at 1000 m, the
    generating one missing at 1 m).  The parallel axes made the chain idealized, and at the 1e-3
    structure tolerance axes 5, 6 were snapped to intersecting too: refinement from a model
    2e-3 off lost branches.  Now axes 5, 6 are snapped only within SNAP_56 of the size, and here
    they are solved as skew (subproblem 6), the chain idealized only for its parallel axes.
    """
    from .fuzz_strategies import build_three_parallel_chain

    chain = build_three_parallel_chain(1151, 1.0, '56_skew', 1e-6, 'random')
    q = np.array([-0.08946599, -1.57245597, 1.38469571, 0.84580475, 2.71792841, -2.89324878])
    assert 'axes 5 and 6 are skew' in choose_solver(chain).why
    T = chain.fk(q)
    home = chain.home.copy()
    home[:3, 3] *= 1000.0
    big, T_big = Chain(chain.axes, chain.points * 1000.0, home), T.copy()
    T_big[:3, 3] *= 1000.0
    large = solve(big, T_big, position_tolerance=1e-3)
    for sol in (solve(chain, T), solve_batch(chain, T[None])[0], large):
        assert contains_config(sol.q, q), sol.q
        assert len(sol.q) == 4
