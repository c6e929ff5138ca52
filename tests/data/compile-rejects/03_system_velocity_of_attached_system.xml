<!-- compile_tree.cc, Compiler::SystemVelocities: a system hung from another system's body has no velocity of its own -->
<MADYMO RELEASE="R7.6">
<CONTROL_ANALYSIS.TIME TIME_END="0.01" TIME_STEP="1e-5"/>
<SYSTEM.MODEL ID="1" NAME="Car">
<BODY.RIGID NAME="Car_bod" MASS="1000" INERTIA="400 1500 1600 0 0 0"/>
<JOINT.TRAN NAME="Car_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Car_bod"/></JOINT.TRAN>
</SYSTEM.MODEL>
<SYSTEM.MODEL ID="2" NAME="Ped">
<CRDSYS_OBJECT.MB NAME="Human_Attachment" BODY="../Car/Car_bod" POS="1 0 0.5"/>
<BODY.RIGID NAME="Pelvis_bod" MASS="10" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.FREE NAME="Human_jnt"><CRDSYS_OBJECT_1.REF CRDSYS_REF="Human_Attachment"/><CRDSYS_OBJECT_2.MB BODY="Pelvis_bod"/></JOINT.FREE>
<INITIAL.MB_VEL LIN_VEL="1 0 0"/>
</SYSTEM.MODEL>
</MADYMO>
