"""A second, independent Rodas4 (Hairer & Wanner II, Sect. VI.4, coefficients of RODAS)
written in NumPy from the method's stage equations in the transformed form (HW II Sect. IV.7,
Eq. (7.25)), with Hairer's step-size controller (fac = err^(1/4)/0.9 clamped to [1/6, 5], plus
Gustafsson's predictive correction after accepted steps; HW II Sect. IV.8).

Not run by the Rust tests: it was used to tell whether the step counts of peel_solver's Rodas
are the method's own or a defect (they are the method's own: same accuracy, and the crate's PI
controller takes about 1.2-1.5 times as many steps as this controller).
Run: python3 rodas_hairer_controller.py   (needs numpy; a few seconds)

Output recorded (tolerance, accepted, rejected, max relative error / end value):
hires 0.0001 92 2 maxrel 1.2547634410344435e-05
hires 1e-06 369 1 maxrel 1.0269907461797268e-07
hires 1e-08 2102 1 maxrel 1.0159292022700704e-10
vdpol 0.0001 306 14 [ 1.70614915 -0.89282958]
vdpol 1e-06 1041 11 [ 1.70616725 -0.89281021]
peel_solver on the same runs (tests/validation/ prints them): HIRES rtol=1e-4/1e-6/1e-8 with
atol=1e-4*rtol: 127/3, 516/0, 3093/0 accepted/rejected; VDPOL rtol=atol=1e-4: 350/88,
rtol=atol=1e-6: 1294/8.
"""
import numpy as np
A21=1.544;A31=0.9466785280815826;A32=0.2557011698983284;A41=3.314825187068521;A42=2.896124015972201;A43=0.9986419139977817
A51=1.221224509226641;A52=6.019134481288629;A53=12.53708332932087;A54=-0.6878860361058950
C21=-5.6688;C31=-2.430093356833875;C32=-0.2063599157091915;C41=-0.1073529058151375;C42=-9.594562251023355;C43=-20.47028614809616
C51=7.496443313967647;C52=-10.24680431464352;C53=-33.99990352819905;C54=11.70890893206160
C61=8.083246795921522;C62=-7.981132988064893;C63=-31.52159432874371;C64=16.31930543123136;C65=-6.058818238834054
G=0.25
def step(f,J,y,h):
    n=len(y); E=np.eye(n)/(h*G)-J(y)
    sol=lambda b: np.linalg.solve(E,b)
    k1=sol(f(y))
    k2=sol(f(y+A21*k1)+C21/h*k1)
    k3=sol(f(y+A31*k1+A32*k2)+(C31*k1+C32*k2)/h)
    k4=sol(f(y+A41*k1+A42*k2+A43*k3)+(C41*k1+C42*k2+C43*k3)/h)
    yn=y+A51*k1+A52*k2+A53*k3+A54*k4
    k5=sol(f(yn)+(C51*k1+C52*k2+C53*k3+C54*k4)/h)
    yn=yn+k5
    k6=sol(f(yn)+(C61*k1+C62*k2+C63*k3+C64*k4+C65*k5)/h)
    return yn+k6, k6
def integrate(f,J,y0,T,rtol,atol,h=1e-6):
    y=np.array(y0,float); t=0.0; nacc=nrej=0; hacc=h; erracc=1.0
    while t<T:
        last=False
        if t+h*1.0001>=T: h=T-t; last=True
        while True:
            y1,e=step(f,J,y,h)
            sk=atol+rtol*np.maximum(abs(y),abs(y1)); err=np.sqrt(np.mean((e/sk)**2))
            fac=max(1/6,min(5,err**0.25/0.9)); hnew=h/fac
            if err<=1:
                nacc+=1
                if nacc>1:
                    fg=(hacc/h)*(err**2/erracc)**0.25/0.9; fg=max(1/6,min(5,fg)); fac=max(fac,fg); hnew=h/fac
                hacc=h; erracc=max(1e-2,err)
                y=y1; t=t+h; h=hnew; break
            nrej+=1; h=hnew; last=False
        if last: break
    return y,nacc,nrej
def hf(y):
    r=280*y[5]*y[7]
    return np.array([-1.71*y[0]+0.43*y[1]+8.32*y[2]+0.0007, 1.71*y[0]-8.75*y[1], -10.03*y[2]+0.43*y[3]+0.035*y[4],
      8.32*y[1]+1.71*y[2]-1.12*y[3], -1.745*y[4]+0.43*y[5]+0.43*y[6], -r+0.69*y[3]+1.71*y[4]-0.43*y[5]+0.69*y[6], r-1.81*y[6], -r+1.81*y[6]])
def hJ(y):
    J=np.zeros((8,8))
    J[0,:3]=[-1.71,0.43,8.32]; J[1,:2]=[1.71,-8.75]; J[2,2:5]=[-10.03,0.43,0.035]; J[3,1:4]=[8.32,1.71,-1.12]
    J[4,4:7]=[-1.745,0.43,0.43]; J[5,3:8]=[0.69,1.71,-280*y[7]-0.43,0.69,-280*y[5]]
    J[6,5:8]=[280*y[7],-1.81,280*y[5]]; J[7,5:8]=[-280*y[7],1.81,-280*y[5]]
    return J
ref=np.array([0.7371312573325668e-3,0.1442485726316185e-3,0.5888729740967575e-4,0.1175651343283149e-2,0.2386356198831331e-2,0.6238968252742796e-2,0.2849998395185769e-2,0.2850001604814231e-2])
for tol in (1e-4,1e-6,1e-8):
    y,a,r=integrate(hf,hJ,[1,0,0,0,0,0,0,0.0057],321.8122,tol,1e-4*tol)
    print('hires',tol,a,r,'maxrel',max(abs(y-ref)/ref))
eps=1e-6
vf=lambda y: np.array([y[1],((1-y[0]**2)*y[1]-y[0])/eps])
vJ=lambda y: np.array([[0,1],[(-2*y[0]*y[1]-1)/eps,(1-y[0]**2)/eps]])
for tol in (1e-4,1e-6):
    y,a,r=integrate(vf,vJ,[2,-0.66],2.0,tol,tol)
    print('vdpol',tol,a,r,y)
