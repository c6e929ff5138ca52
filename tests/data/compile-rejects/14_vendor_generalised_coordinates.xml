<!-- compile_tree.cc, Compiler::JointPosition: Q1..Q7 in the forms the vendor's exporter writes (docs/vendor-decks.md): a spherical joint's neutral Q1..Q4, ORIENT with Q5..Q7 on a free joint, Q1 on a translational joint; the neutral values the docs' sed line removes -->
<MADYMO RELEASE="R7.6">
<CONTROL_ANALYSIS.TIME TIME_END="0.01" TIME_STEP="1e-5"/>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A_bod" MASS="1" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.FREE NAME="A_jnt"><CRDSYS_OBJECT_1.REF POS="0 0 1"/><CRDSYS_OBJECT_2.MB BODY="A_bod"/></JOINT.FREE>
<BODY.RIGID NAME="B_bod" MASS="1" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.SPHE NAME="B_jnt"><CRDSYS_OBJECT_1.MB BODY="A_bod" POS="0 0 -0.2"/><CRDSYS_OBJECT_2.MB BODY="B_bod"/></JOINT.SPHE>
<BODY.RIGID NAME="C_bod" MASS="1" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.TRAN NAME="C_jnt"><CRDSYS_OBJECT_1.MB BODY="B_bod"/><CRDSYS_OBJECT_2.MB BODY="C_bod"/></JOINT.TRAN>
<ORIENTATION.SUCCESSIVE_ROT NAME="A_ori" AXIS_1="X" R1="0.0" AXIS_2="Y" R2="0.0" AXIS_3="Z" R3="0.0"/>
<INITIAL.JOINT_POS JOINT="A_jnt" ORIENT="A_ori" Q5="0.0" Q6="0.0" Q7="0.0"/>
<INITIAL.JOINT_POS JOINT="B_jnt" Q1="1.4142135624" Q2="0.0" Q3="0.0" Q4="0.0"/>
<INITIAL.JOINT_POS JOINT="C_jnt" Q1="0.0"/>
</SYSTEM.MODEL>
</MADYMO>
