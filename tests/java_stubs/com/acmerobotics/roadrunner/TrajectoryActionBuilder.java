// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of RoadRunner 1.0.1 (acmerobotics/road-runner tag v1.0.1, road-runner/actions/src/main/
// kotlin/com/acmerobotics/roadrunner/Actions.kt, class TrajectoryActionBuilder), as Java sees the Kotlin:
// each @JvmOverloads method with its trailing optional constraint arguments left off one by one, each
// heading or tangent taken as a Double or a Rotation2d. Not the library: only the builder's methods.
package com.acmerobotics.roadrunner;

public final class TrajectoryActionBuilder {
    private TrajectoryActionBuilder() {
    }

    public TrajectoryActionBuilder strafeTo(Vector2d pos) {
        return this;
    }

    public TrajectoryActionBuilder strafeTo(Vector2d pos, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeTo(Vector2d pos, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeToConstantHeading(Vector2d pos) {
        return this;
    }

    public TrajectoryActionBuilder strafeToConstantHeading(Vector2d pos, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeToConstantHeading(Vector2d pos, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeToLinearHeading(Vector2d pos, double heading) {
        return this;
    }

    public TrajectoryActionBuilder strafeToLinearHeading(Vector2d pos, double heading, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeToLinearHeading(Vector2d pos, double heading, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeToLinearHeading(Vector2d pos, Rotation2d heading) {
        return this;
    }

    public TrajectoryActionBuilder strafeToLinearHeading(Vector2d pos, Rotation2d heading, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeToLinearHeading(Vector2d pos, Rotation2d heading, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeToSplineHeading(Vector2d pos, double heading) {
        return this;
    }

    public TrajectoryActionBuilder strafeToSplineHeading(Vector2d pos, double heading, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeToSplineHeading(Vector2d pos, double heading, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeToSplineHeading(Vector2d pos, Rotation2d heading) {
        return this;
    }

    public TrajectoryActionBuilder strafeToSplineHeading(Vector2d pos, Rotation2d heading, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder strafeToSplineHeading(Vector2d pos, Rotation2d heading, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineTo(Vector2d pos, double tangent) {
        return this;
    }

    public TrajectoryActionBuilder splineTo(Vector2d pos, double tangent, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineTo(Vector2d pos, double tangent, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineTo(Vector2d pos, Rotation2d tangent) {
        return this;
    }

    public TrajectoryActionBuilder splineTo(Vector2d pos, Rotation2d tangent, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineTo(Vector2d pos, Rotation2d tangent, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToConstantHeading(Vector2d pos, double tangent) {
        return this;
    }

    public TrajectoryActionBuilder splineToConstantHeading(Vector2d pos, double tangent, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToConstantHeading(Vector2d pos, double tangent, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToConstantHeading(Vector2d pos, Rotation2d tangent) {
        return this;
    }

    public TrajectoryActionBuilder splineToConstantHeading(Vector2d pos, Rotation2d tangent, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToConstantHeading(Vector2d pos, Rotation2d tangent, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToLinearHeading(Pose2d pose, double tangent) {
        return this;
    }

    public TrajectoryActionBuilder splineToLinearHeading(Pose2d pose, double tangent, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToLinearHeading(Pose2d pose, double tangent, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToLinearHeading(Pose2d pose, Rotation2d tangent) {
        return this;
    }

    public TrajectoryActionBuilder splineToLinearHeading(Pose2d pose, Rotation2d tangent, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToLinearHeading(Pose2d pose, Rotation2d tangent, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToSplineHeading(Pose2d pose, double tangent) {
        return this;
    }

    public TrajectoryActionBuilder splineToSplineHeading(Pose2d pose, double tangent, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToSplineHeading(Pose2d pose, double tangent, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToSplineHeading(Pose2d pose, Rotation2d tangent) {
        return this;
    }

    public TrajectoryActionBuilder splineToSplineHeading(Pose2d pose, Rotation2d tangent, VelConstraint velConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder splineToSplineHeading(Pose2d pose, Rotation2d tangent, VelConstraint velConstraintOverride, AccelConstraint accelConstraintOverride) {
        return this;
    }

    public TrajectoryActionBuilder turn(double angle) {
        return this;
    }

    public TrajectoryActionBuilder turn(double angle, TurnConstraints turnConstraintsOverride) {
        return this;
    }

    public TrajectoryActionBuilder turnTo(double heading) {
        return this;
    }

    public TrajectoryActionBuilder turnTo(double heading, TurnConstraints turnConstraintsOverride) {
        return this;
    }

    public TrajectoryActionBuilder setTangent(double r) {
        return this;
    }

    public TrajectoryActionBuilder turnTo(Rotation2d heading) {
        return this;
    }

    public TrajectoryActionBuilder turnTo(Rotation2d heading, TurnConstraints turnConstraintsOverride) {
        return this;
    }

    public TrajectoryActionBuilder setTangent(Rotation2d r) {
        return this;
    }

    public TrajectoryActionBuilder setReversed(boolean reversed) {
        return this;
    }

    public TrajectoryActionBuilder waitSeconds(double t) {
        return this;
    }

    public TrajectoryActionBuilder stopAndAdd(Action a) {
        return this;
    }

    public TrajectoryActionBuilder stopAndAdd(InstantFunction f) {
        return this;
    }

    public TrajectoryActionBuilder afterDisp(double ds, Action a) {
        return this;
    }

    public TrajectoryActionBuilder afterDisp(double ds, InstantFunction f) {
        return this;
    }

    public TrajectoryActionBuilder afterTime(double dt, Action a) {
        return this;
    }

    public TrajectoryActionBuilder afterTime(double dt, InstantFunction f) {
        return this;
    }

    public TrajectoryActionBuilder endTrajectory() {
        return this;
    }

    public TrajectoryActionBuilder fresh() {
        return this;
    }

    public Action build() {
        return new SleepAction(0.0);
    }
}
