"""Independent reference values for peel_solver::problems, computed with SciPy's Radau (RADAU5,
order 5; a different method family from the crate's Rodas4) with the exact Jacobian.

Not run by the Rust tests: it records how the values quoted in src/problems/ were obtained.
Run: python3 independent_references.py   (needs numpy and scipy; about one minute)

Output recorded with SciPy 1.17.1, NumPy 2.4.6:
rob40 1e-12 [0.7158270687194064, 9.185534764557785e-06, 0.2841637457458302]
rob40 1e-13 [0.7158270687194058, 9.185534764557781e-06, 0.28416374574583]
rob1e11 1e-11 [2.0833401497008322e-08, 8.333360770332922e-14, 0.9999999791665167]
rob1e11 1e-12 [2.0833401496998945e-08, 8.333360770329122e-14, 0.9999999791665228]
vdp [2, 0] 1e-11 [1.7061677321704702, -0.892809701024811]
vdp [2, 0] 1e-12 [1.7061677321704154, -0.8928097010248699]
vdp [2, 0] 1e-13 [1.7061677321705264, -0.8928097010247565]
vdp [2, -0.66] 1e-11 [1.7061674375431826, -0.8928100165511138]
vdp [2, -0.66] 1e-12 [1.7061674375431832, -0.8928100165511125]
vdp [2, -0.66] 1e-13 [1.7061674375431788, -0.8928100165511172]
hires 1e-12 [0.0007371312573325661, 0.00014424857263161832, 5.888729740967564e-05, 0.0011756513432831471,
             0.002386356198831325, 0.006238968252742803, 0.002849998395185759, 0.0028500016048142204]
hires 1e-13 [0.0007371312573325724, 0.0001442485726316196, 5.88872974096768e-05, 0.0011756513432831588,
             0.002386356198831512, 0.006238968252743431, 0.0028499983951858518, 0.0028500016048141306]

Conclusions used in src/problems/:
- Robertson t=40: Y_REF_T40 from the rtol=1e-13 run (agrees with rtol=1e-12 to 1e-15 relative).
- Robertson t=1e11 and HIRES: agree with the Test Set references to ~1e-12 relative.
- VDPOL (eps=1e-6): the Test Set reference (1.706167732170469, -0.8928097010248125) is the solution
  from y0=(2, 0); from Hairer's y0=(2, -0.66) the solution at t=2 differs by 1.7e-7 relative
  (Y_REF_T2_HAIRER = (1.706167437543183, -0.892810016551113)).
"""
import numpy as np
from scipy.integrate import solve_ivp
np.set_printoptions(precision=16)
def rob(t,y):
    k1,k2,k3=0.04,3e7,1e4
    return [-k1*y[0]+k3*y[1]*y[2], k1*y[0]-k3*y[1]*y[2]-k2*y[1]**2, k2*y[1]**2]
def robj(t,y):
    k1,k2,k3=0.04,3e7,1e4
    return [[-k1,k3*y[2],k3*y[1]],[k1,-k3*y[2]-2*k2*y[1],-k3*y[1]],[0,2*k2*y[1],0]]
for rt in (1e-12,1e-13):
    s=solve_ivp(rob,(0,40),[1,0,0],method='Radau',jac=robj,rtol=rt,atol=[1e-20,1e-24,1e-20])
    print('rob40',rt,repr(s.y[:,-1].tolist()))
for rt in (1e-11,1e-12):
    s=solve_ivp(rob,(0,1e11),[1,0,0],method='Radau',jac=robj,rtol=rt,atol=[1e-22,1e-26,1e-20])
    print('rob1e11',rt,repr(s.y[:,-1].tolist()))
eps=1e-6
def vdp(t,y): return [y[1],((1-y[0]**2)*y[1]-y[0])/eps]
def vdpj(t,y): return [[0,1],[(-2*y[0]*y[1]-1)/eps,(1-y[0]**2)/eps]]
for y0 in ([2,0],[2,-0.66]):
  for rt in (1e-11,1e-12,1e-13):
    s=solve_ivp(vdp,(0,2),y0,method='Radau',jac=vdpj,rtol=rt,atol=rt*1e-2)
    print('vdp',y0,rt,repr(s.y[:,-1].tolist()))
def hires(t,y):
    r=280*y[5]*y[7]
    return [-1.71*y[0]+0.43*y[1]+8.32*y[2]+0.0007, 1.71*y[0]-8.75*y[1], -10.03*y[2]+0.43*y[3]+0.035*y[4],
      8.32*y[1]+1.71*y[2]-1.12*y[3], -1.745*y[4]+0.43*y[5]+0.43*y[6], -r+0.69*y[3]+1.71*y[4]-0.43*y[5]+0.69*y[6], r-1.81*y[6], -r+1.81*y[6]]
for rt in (1e-12,1e-13):
    s=solve_ivp(hires,(0,321.8122),[1,0,0,0,0,0,0,0.0057],method='Radau',rtol=rt,atol=rt*1e-4)
    print('hires',rt,repr(s.y[:,-1].tolist()))
