<!-- compile_loads.cc, Compiler::Motions: a spherical joint has no scalar rotation to prescribe -->
<MADYMO RELEASE="R7.6">
<CONTROL_ANALYSIS.TIME TIME_END="0.01" TIME_STEP="1e-5"/>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A_bod" MASS="1" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.SPHE NAME="A_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A_bod"/></JOINT.SPHE>
<FUNCTION.XY NAME="k_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
1 1000
]]></TABLE></FUNCTION.XY>
<MOTION.JOINT_POS NAME="A_mot" JOINT="A_jnt" R1_FUNC="k_fun"/>
</SYSTEM.MODEL>
</MADYMO>
