#!/usr/bin/env python3
"""Writes the facet test decks of this folder (README.md): box_on_plane.xml, ball_on_plane.xml."""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
GRAVITY = ('<FUNCTION.XY NAME="g"><TABLE TYPE="XY_PAIR"><![CDATA[\n| XI YI |\n0 -9.81\n1 -9.81\n'
           ']]></TABLE></FUNCTION.XY>\n<LOAD.SYSTEM_ACC NAME="Gravity" SYSTEM_LIST="ALL" AZ_FUNC="g"/>')


def mesh(name, body, nodes, tris, quads):
    out = [f'<FE_MODEL NAME="{name}">', '<COORDINATE.CARTESIAN><![CDATA[\n| ID XI YI ZI |']
    out += ['%d %.9g %.9g %.9g' % n for n in nodes]
    out.append(']]></COORDINATE.CARTESIAN>')
    if tris:
        out.append('<ELEMENT.TRIAD3><![CDATA[\n| ID PART N1 N2 N3 |')
        out += ['%d 1 %d %d %d' % t for t in tris]
        out.append(']]></ELEMENT.TRIAD3>')
    out.append('<ELEMENT.QUAD4><![CDATA[\n| ID PART N1 N2 N3 N4 |')
    out += ['%d 1 %d %d %d %d' % q for q in quads]
    out.append(']]></ELEMENT.QUAD4>')
    out += ['<PART ID="1" NAME="Skin_prt" MATERIAL="Skin_mat" PROPERTY="Skin_prp"/>',
            '<MATERIAL.NULL NAME="Skin_mat" CONTACT_CHAR="Skin_chr"/>',
            '<PROPERTY.SHELL NAME="Skin_prp" THICK="0.002"/>',
            f'<SUPPORT NAME="Skin_sup" BODY="/S/{body}" NODE_LIST="' +
            ' '.join(str(n[0]) for n in nodes) + '"/>',
            '<GROUP_FE NAME="Skin_gfe" PART_LIST="Skin_prt"/>', '</FE_MODEL>']
    return out


def deck(comment, head, fe, stiffness, contact_attrs):
    out = [f'<!-- {comment} -->', '<MADYMO RELEASE="R7.6">'] + head + fe
    out += ['<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2="1 -1 0" POINT_3="-1 1 0"/>',
            '<CHARACTERISTIC.CONTACT NAME="Skin_chr" CONTACT_MODEL="STRESS" LOAD_FUNC="Skin_fun"/>',
            '<FUNCTION.XY NAME="Skin_fun"><TABLE TYPE="XY_PAIR"><![CDATA[\n| XI YI |\n0 0\n'
            f'1 {stiffness}\n]]></TABLE></FUNCTION.XY>',
            f'<CONTACT.MB_FE NAME="Floor_cnt" MASTER_SURFACE="Floor_pln" SLAVE_SURFACE="/S/{fe[0][16:-2]}/Skin_gfe" '
            f'{contact_attrs}><CONTACT_FORCE.CHAR CONTACT_TYPE="SLAVE"/></CONTACT.MB_FE>',
            '</SYSTEM.MODEL>', GRAVITY, '</MADYMO>']
    return '\n'.join(out) + '\n'


def box():
    n, side, z0 = 4, 0.2, -0.05
    nodes = [(1 + i + j * (n + 1), -0.5 * side + side * i / n, -0.5 * side + side * j / n, z0)
             for j in range(n + 1) for i in range(n + 1)]
    quads = []
    for j in range(n):
        for i in range(n):
            a = 1 + i + j * (n + 1)
            quads.append((1 + i + j * n, a, a + 1, a + n + 2, a + n + 1))
    head = ['<CONTROL_ANALYSIS.TIME TIME_END="0.05" TIME_STEP="1e-5"/>', '<SYSTEM.MODEL NAME="S">',
            '<BODY.RIGID NAME="Box_bod" MASS="10" INERTIA="0.05 0.05 0.05 0 0 0"/>',
            '<JOINT.FREE NAME="Box_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Box_bod"/></JOINT.FREE>',
            '<INITIAL.JOINT_POS JOINT="Box_jnt" D3="0.0509"/>']
    return deck('A 10 kg box whose bottom is a facet square (0.2 m, 4 x 4 quads, 2 mm null shells) '
                'resting on a plane (tests/data/facets/README.md)', head,
                mesh('Skin_fem', 'Box_bod', nodes, [], quads), '1e7', 'FRIC_COEF="0.3" DAMP_COEF="5e4"')


def ball():
    nu, nv, r = 24, 12, 0.1
    nodes, idx = [(1, 0, 0, r)], {}
    for j in range(1, nv):
        th = math.pi * j / nv
        for i in range(nu):
            ph = 2 * math.pi * i / nu
            idx[(i, j)] = len(nodes) + 1
            nodes.append((len(nodes) + 1, r * math.sin(th) * math.cos(ph),
                          r * math.sin(th) * math.sin(ph), r * math.cos(th)))
    bottom = len(nodes) + 1
    nodes.append((bottom, 0, 0, -r))
    tris, quads, e = [], [], 1
    for i in range(nu):
        tris.append((e, 1, idx[(i, 1)], idx[((i + 1) % nu, 1)]))
        e += 1
    for j in range(1, nv - 1):
        for i in range(nu):
            quads.append((e, idx[(i, j)], idx[(i, j + 1)], idx[((i + 1) % nu, j + 1)], idx[((i + 1) % nu, j)]))
            e += 1
    for i in range(nu):
        tris.append((e, bottom, idx[((i + 1) % nu, nv - 1)], idx[(i, nv - 1)]))
        e += 1
    head = ['<CONTROL_ANALYSIS.TIME TIME_END="0.2" TIME_STEP="1e-5"/>',
            '<CONTROL_OUTPUT TIME_STEP="1e-4" TIME_STEP_ANI="5e-3"/>', '<SYSTEM.MODEL NAME="S">',
            '<BODY.RIGID NAME="Ball_bod" MASS="2" INERTIA="0.008 0.008 0.008 0 0 0"/>',
            '<JOINT.FREE NAME="Ball_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Ball_bod"/></JOINT.FREE>',
            '<INITIAL.JOINT_POS JOINT="Ball_jnt" D1="-0.3" D3="0.2"/>',
            '<INITIAL.JOINT_VEL JOINT="Ball_jnt" V1="2" V3="-1" V5="20"/>']
    return deck('A 2 kg ball whose skin is a 0.1 m facet sphere (266 nodes) thrown spinning onto a '
                'plane (tests/data/facets/README.md)', head,
                mesh('Ball_fem', 'Ball_bod', nodes, tris, quads), '2e8', 'FRIC_COEF="0.4" DAMP_COEF="2e5"')


if __name__ == '__main__':
    for name, text in (('box_on_plane.xml', box()), ('ball_on_plane.xml', ball())):
        with open(os.path.join(HERE, name), 'w') as f:
            f.write(text)
