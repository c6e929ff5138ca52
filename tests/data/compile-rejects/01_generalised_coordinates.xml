<!-- compile_tree.cc, Compiler::JointPosition: Q1..Q7 are valid deck language but the solver reads D1..D3 and R1..R3 -->
<MADYMO RELEASE="R7.6">
<CONTROL_ANALYSIS.TIME TIME_END="0.01" TIME_STEP="1e-5"/>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A_bod" MASS="1" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.REVO NAME="A_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A_bod"/></JOINT.REVO>
<INITIAL.JOINT_POS JOINT="A_jnt" Q1="0.1"/>
</SYSTEM.MODEL>
</MADYMO>
